// The commands: wire inputs, timeline, scheme, backend and sink together.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/progress.h"
#include "cli/settings.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "io/inputs.h"
#include "io/mesh_reader.h"
#include "io/mesh_writers.h"

namespace kb {

namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point start) {
    return std::chrono::duration<double>(clock::now() - start).count();
}

// The one piece of process-wide state: which signal asked us to stop. The bake loop polls
// it between frames; unfinished outputs are then discarded by their owners.
std::atomic<int> g_stop_signal{0};

void on_stop_signal(int sig) { g_stop_signal.store(sig); }

void install_stop_handlers() {
    struct sigaction sa = {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

void warn(const Settings& s, const std::string& text) {
    if (!s.quiet) std::fprintf(stderr, "Warning: %s\n", text.c_str());
}

Timeline timeline_for(const Settings& s, size_t keyframes) {
    if (!s.times.empty() && !s.times_file.empty())
        throw InputError("--times and --times-file: give one of them, not both");
    std::vector<double> times;
    if (!s.times.empty()) times = parse_times(s.times, "--times");
    if (!s.times_file.empty()) {
        std::FILE* f = std::fopen(s.times_file.c_str(), "rb");
        if (!f) throw InputError(s.times_file + ": cannot open times file");
        std::string text;
        char buf[4096];
        size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0 && text.size() < (size_t(1) << 24))
            text.append(buf, n);
        std::fclose(f);
        times = parse_times(text, s.times_file);
    }
    return make_timeline(keyframes, s.duration, times, s.fps);
}

Scheme scheme_for(const Settings& s) {
    if (auto scheme = parse_scheme(s.scheme)) return *scheme;
    std::string names;
    for (const auto& n : scheme_names()) names += " " + n;
    throw InputError("--scheme " + s.scheme + ": unknown scheme (one of:" + names + ")");
}

struct DeviceChoice {
    std::string note;  // why this device
};

DeviceChoice choose_device(const Settings& s) {
    if (s.device == "cuda")
        throw UnavailableError(
            "--device cuda: this keybake was built without the CUDA backend (nvcc was not found "
            "at build time)");
    if (s.device == "auto") return {"built without CUDA: using the CPU"};
    return {"--device cpu"};
}

std::unique_ptr<FrameSink> sink_for(const Settings& s) {
    std::string ext = std::filesystem::path(s.output).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    if (ext == ".pc2") return make_pc2_writer(s.output);
    if (ext == ".glb" || ext == ".gltf")
        throw UnavailableError(s.output + ": glTF output is not in this build yet");
    auto format = mesh_format_for(s.output);
    if (!format)
        throw InputError(s.output +
                         ": unknown output type (use frames/frame_%04d.ply, .off, .obj or .pc2)");
    auto pattern = parse_frame_pattern(s.output);
    if (!pattern)
        throw InputError(s.output +
                         ": one mesh per frame needs a frame number field, e.g. frame_%04d" + ext);
    return make_frame_mesh_writer(*pattern, *format, s.ascii);
}

nlohmann::json bounds_json(const Bounds& b) {
    return {{b.min[0], b.min[1], b.min[2]}, {b.max[0], b.max[1], b.max[2]}};
}

}  // namespace

int run_bake(const Settings& s) {
    auto start = clock::now();
    install_stop_handlers();
    ThreadPool pool(s.threads);

    // Everything that can be checked before reading the poses is checked first.
    Scheme scheme = scheme_for(s);
    DeviceChoice device = choose_device(s);
    std::unique_ptr<FrameSink> sink = sink_for(s);

    std::vector<std::string> paths = expand_inputs(s.inputs);
    std::vector<std::string> warnings;
    PoseSet poses = load_poses(paths, pool, warnings);
    for (const auto& w : warnings) warn(s, w);
    Timeline timeline = timeline_for(s, poses.keyframe_count());
    FrameRange range = parse_frame_range(s.frames, timeline.frame_count());
    double read_seconds = seconds_since(start);

    std::unique_ptr<Backend> backend = make_cpu_backend(poses, pool);
    Progress progress(!s.quiet && isatty(2), "baking");
    BakeHooks hooks;
    hooks.cancel = &g_stop_signal;
    hooks.progress = [&](int64_t done, int64_t total) { progress.update(done, total); };

    BakeTimings timings;
    try {
        timings = bake(BakeContext{poses, timeline, scheme, range}, *backend, *sink, hooks);
    } catch (const Cancelled& c) {
        progress.clear();
        std::fprintf(stderr, "Interrupted (%s): %zu complete frame file(s) kept, no partial file\n",
                     c.signal == SIGTERM ? "SIGTERM" : "SIGINT", sink->outputs().size());
        return 128 + c.signal;
    }
    progress.clear();
    double total = seconds_since(start);

    if (!s.quiet)
        std::fprintf(stderr,
                     "Baked frames %lld..%lld (%lld of %lld) of %zu vertices from %zu keyframes "
                     "with %s on %s (%d threads) in %.2f s -> %s\n",
                     (long long)range.first, (long long)range.last - 1, (long long)range.count(),
                     (long long)timeline.frame_count(), poses.vertex_count(),
                     poses.keyframe_count(), scheme_name(scheme), backend->name().c_str(),
                     pool.thread_count(), total, s.output.c_str());
    if (s.json) {
        nlohmann::json j = {
            {"frames", range.count()},
            {"first_frame", range.first},
            {"total_frames", timeline.frame_count()},
            {"vertices", poses.vertex_count()},
            {"faces", poses.face_count()},
            {"keyframes", poses.keyframe_count()},
            {"inputs", poses.names},
            {"key_times", timeline.key_times},
            {"fps", timeline.fps},
            {"scheme", scheme_name(scheme)},
            {"device", backend->name()},
            {"device_note", device.note},
            {"threads", pool.thread_count()},
            {"outputs", sink->outputs()},
            {"warnings", warnings},
            {"seconds",
             {{"read", read_seconds},
              {"blend", timings.blend},
              {"write", timings.write},
              {"total", total}}}};
        std::printf("%s\n", j.dump().c_str());
    }
    return 0;
}

int run_info(const Settings& s) {
    std::vector<std::string> paths = expand_inputs(s.inputs);
    nlohmann::json poses = nlohmann::json::array();
    Mesh first;
    std::string mismatch;
    for (size_t i = 0; i < paths.size(); ++i) {
        Mesh mesh = read_mesh(paths[i]);
        Bounds b = mesh_bounds(mesh.positions.data(), mesh.vertex_count());
        poses.push_back({{"path", paths[i]},
                         {"vertices", mesh.vertex_count()},
                         {"faces", mesh.face_count()},
                         {"colors", mesh.has_colors()},
                         {"bounds", bounds_json(b)}});
        if (!s.json)
            std::printf("%s: %zu vertices, %zu faces, %s, bounds [%g %g %g] .. [%g %g %g]\n",
                        paths[i].c_str(), mesh.vertex_count(), mesh.face_count(),
                        mesh.has_colors() ? "vertex colours" : "no colours", b.min[0], b.min[1],
                        b.min[2], b.max[0], b.max[1], b.max[2]);
        if (i == 0) {
            first = std::move(mesh);
            first.positions = {};
        } else if (mismatch.empty()) {
            if (mesh.vertex_count() != poses[0]["vertices"].get<size_t>())
                mismatch = paths[i] + ": vertex count " + std::to_string(mesh.vertex_count()) +
                           " vs " + std::to_string(poses[0]["vertices"].get<size_t>()) + " in " +
                           paths[0];
            else if (std::string d = face_difference(first, mesh); !d.empty())
                mismatch = paths[i] + ": " + d + " from " + paths[0];
        }
    }
    if (s.json) {
        nlohmann::json j = {{"poses", poses}, {"topology_match", mismatch.empty()}};
        if (!mismatch.empty()) j["topology_note"] = mismatch;
        std::printf("%s\n", j.dump().c_str());
    } else if (paths.size() > 1) {
        std::printf("topology: %s\n", mismatch.empty() ? "all poses share vertices and faces"
                                                       : ("differs: " + mismatch).c_str());
    }
    return 0;
}

}  // namespace kb

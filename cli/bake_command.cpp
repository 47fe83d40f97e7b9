// keybake bake: inputs -> pose set -> timeline -> backend -> sink.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "io/gltf_writer.h"
#include "io/inputs.h"
#include "io/mesh_writers.h"

namespace kb {

namespace {

struct BakeSettings {
    std::vector<std::string> inputs;
    std::string output;
    TimingSettings timing;
    std::string scheme = "bezier2";
    std::string device = "auto";
    std::string gltf_curve = "sampled";
    std::string sparse = "auto";
    std::string up = "y";
    bool compress = false;
    int threads = 0;
    int cuda_block = 256;
    bool ascii = false;
    bool json = false;
    bool quiet = false;
};

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

std::unique_ptr<FrameSink> sink_for(const BakeSettings& s, std::vector<std::string>& notes) {
    std::string ext = lower_extension(s.output);
    if (ext == ".glb" || ext == ".gltf") {
        GltfOptions o;
        o.binary = ext == ".glb";
        o.curve = s.gltf_curve == "exact" ? GltfOptions::Curve::exact : GltfOptions::Curve::sampled;
        o.sparse = s.sparse == "on"    ? GltfOptions::Sparse::on
                   : s.sparse == "off" ? GltfOptions::Sparse::off
                                       : GltfOptions::Sparse::auto_;
        o.compress = s.compress;
        o.z_up = s.up == "z";
        return make_gltf_writer(s.output, o, &notes);
    }
    if (ext == ".pc2") return make_pc2_writer(s.output);
    auto format = mesh_format_for(s.output);
    if (!format)
        throw InputError(s.output +
                         ": unknown output type (use anim.glb, anim.gltf, "
                         "frames/frame_%04d.ply, .off, .obj or anim.pc2)");
    auto pattern = parse_frame_pattern(s.output);
    if (!pattern)
        throw InputError(s.output +
                         ": one mesh per frame needs a frame number field, e.g. frame_%04d" + ext);
    return make_frame_mesh_writer(*pattern, *format, s.ascii);
}

int run_bake(const BakeSettings& s) {
    auto start = std::chrono::steady_clock::now();
    install_stop_handlers();
    ThreadPool pool(s.threads);

    // Everything that can be checked before reading the poses is checked first.
    Scheme scheme = scheme_for(s.scheme);
    DeviceChoice device = choose_device(s.device, s.cuda_block);
    device.quiet = s.quiet;
    std::vector<std::string> notes;
    std::unique_ptr<FrameSink> sink = sink_for(s, notes);

    std::vector<std::string> paths = expand_inputs(s.inputs);
    std::vector<std::string> warnings;
    PoseSet poses = load_poses(paths, pool, warnings);
    Timeline timeline = timeline_for(s.timing, poses.keyframe_count());
    FrameRange range = parse_frame_range(s.timing.frames, timeline.frame_count());
    double read_seconds = seconds_since(start);

    std::unique_ptr<Backend> backend = make_backend(device, poses, pool);
    Progress progress(!s.quiet && isatty(2), "baking");
    BakeHooks hooks;
    hooks.cancel = &stop_signal();
    hooks.progress = [&](int64_t done, int64_t total) { progress.update(done, total); };

    BakeTimings timings;
    try {
        timings = bake(BakeContext{poses, timeline, scheme, range}, *backend, *sink, hooks);
    } catch (const Cancelled& c) {
        progress.clear();
        std::fprintf(stderr,
                     "Interrupted (%s): %zu complete output file(s) kept, no partial file\n",
                     c.signal == SIGTERM ? "SIGTERM" : "SIGINT", sink->outputs().size());
        return 128 + c.signal;
    }
    progress.clear();
    warnings.insert(warnings.end(), notes.begin(), notes.end());
    for (const auto& w : warnings) print_warning(s.quiet, w);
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
        nlohmann::json j = {{"frames", range.count()},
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

}  // namespace

Command add_bake_command(CLI::App& app) {
    auto s = std::make_shared<BakeSettings>();
    CLI::App* cmd = app.add_subcommand("bake", "Interpolate the poses and write the animation");
    cmd->add_option("POSE", s->inputs, "Pose files, directories (natural order) or @list.txt")
        ->required();
    cmd->add_option("-o,--output", s->output,
                    "anim.glb | anim.gltf | frames/frame_%04d.ply|.off|.obj | anim.pc2")
        ->required();
    add_scheme_option(*cmd, s->scheme);
    cmd->add_option("--device", s->device, "auto, cpu or cuda")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
    cmd->add_option("--threads", s->threads, "CPU threads (default: every core)");
    cmd->add_option("--cuda-block", s->cuda_block,
                    "CUDA threads per block: a multiple of 32, 32 to 1024")
        ->capture_default_str();
    cmd->add_flag("--json", s->json, "Print a one-object JSON summary to stdout");
    cmd->add_flag("-q,--quiet", s->quiet, "No messages except errors");
    add_timing_options(*cmd, s->timing);
    cmd->add_flag("--ascii", s->ascii, "ASCII PLY instead of binary little-endian")
        ->group("Mesh output");
    cmd->add_option("--gltf-curve", s->gltf_curve,
                    "sampled (LINEAR key per frame) or exact (CUBICSPLINE at segment boundaries)")
        ->capture_default_str()
        ->check(CLI::IsMember({"sampled", "exact"}))
        ->group("glTF output");
    cmd->add_option("--sparse", s->sparse, "Sparse morph targets: auto (when smaller), on, off")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->group("glTF output");
    cmd->add_flag("--compress", s->compress,
                  "Quantize + meshopt-compress (KHR_mesh_quantization, EXT_meshopt_compression)")
        ->group("glTF output");
    cmd->add_option("--up", s->up, "Up axis of the poses: y, or z (Blender); glTF is written Y-up")
        ->capture_default_str()
        ->check(CLI::IsMember({"y", "z"}))
        ->group("glTF output");
    return {cmd, [s] { return run_bake(*s); }};
}

}  // namespace kb

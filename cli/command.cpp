#include "cli/command.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.h"
#ifdef KEYBAKE_HAS_CUDA
#include "cuda/cuda_backend.h"
#endif

namespace kb {

void add_timing_options(CLI::App& cmd, TimingSettings& s) {
    cmd.add_option("--fps", s.fps, "Frames per second")->capture_default_str()->group("Timing");
    cmd.add_option("--duration", s.duration,
                   "Seconds from first to last keyframe (default: 0.2 per keyframe interval)")
        ->group("Timing");
    cmd.add_option("--times", s.times, "Keyframe times in seconds, e.g. 0,0.25,0.4 (one per pose)")
        ->group("Timing");
    cmd.add_option("--times-file", s.times_file, "File with one keyframe time per line")
        ->group("Timing");
    cmd.add_option("--frames", s.frames,
                   "Global frame range A:B (A <= f < B; either side may be empty)")
        ->group("Timing");
}

void print_dry_run_keyframes(const PoseSet& poses, const Timeline& timeline) {
    std::printf("keyframes (%zu, %zu vertices, %zu faces):\n", poses.keyframe_count(),
                poses.vertex_count(), poses.face_count());
    for (size_t k = 0; k < poses.keyframe_count(); ++k)
        std::printf("  %3zu  t=%.6g s  %s\n", k, timeline.key_times[k], poses.names[k].c_str());
}

void print_dry_run_outputs(const std::vector<std::string>& outputs) {
    std::printf("outputs (%zu): %s%s%s\n", outputs.size(),
                outputs.empty() ? "" : outputs.front().c_str(),
                outputs.size() > 2    ? " ... "
                : outputs.size() == 2 ? " "
                                      : "",
                outputs.size() > 1 ? outputs.back().c_str() : "");
    std::printf("dry run: nothing was written\n");
}

double peak_memory_mib() {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    double kib = 0;
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, "VmHWM:", 6) == 0) kib = std::strtod(line + 6, nullptr);
    std::fclose(f);
    return kib / 1024;
}

void print_dry_run_window(const PoseSet& poses, Scheme scheme) {
    const size_t p = poses.keyframe_count(), w = scheme_support(scheme, p);
    const char* why = scheme == Scheme::bezier
                          ? "the global bezier weighs every keyframe in every frame"
                      : scheme == Scheme::linear ? "a frame blends its two neighbouring keyframes"
                      : scheme == Scheme::catmull_rom || scheme == Scheme::bspline
                          ? "a frame blends the four keyframes around it"
                          : "a frame blends its segment's three keyframes";
    if (!poses.streamed())
        std::printf("keyframe window: all %zu keyframes held (%s)\n", p, why);
    else
        std::printf("keyframe window: %zu of %zu keyframes held at once, and one read ahead (%s)\n",
                    w, p, why);
}

nlohmann::json dry_run_keyframes_json(const PoseSet& poses, const Timeline& timeline) {
    nlohmann::json keys = nlohmann::json::array();
    for (size_t k = 0; k < poses.keyframe_count(); ++k)
        keys.push_back({{"index", k}, {"time", timeline.key_times[k]}, {"path", poses.names[k]}});
    return keys;
}

void add_scheme_option(CLI::App& cmd, std::string& scheme) {
    std::string names;
    for (const auto& n : scheme_names()) names += (names.empty() ? "" : ", ") + n;
    cmd.add_option("--scheme", scheme, "Interpolation: " + names)->capture_default_str();
}

std::unique_ptr<Backend> make_backend(DeviceChoice& device, const PoseSet& poses, ThreadPool& pool,
                                      [[maybe_unused]] Scheme scheme) {
#ifdef KEYBAKE_HAS_CUDA
    if (device.cuda) {
        CudaOptions options;
        options.block = device.cuda_block;
        // The window's keyframes and the one it reads ahead.
        options.window_keys = scheme_support(scheme, poses.keyframe_count()) + 1;
        try {
            return std::make_unique<CudaBackend>(poses, options);
        } catch (const UnavailableError& e) {  // no usable device, or CudaMemoryError
            if (device.required) throw UnavailableError(std::string("--device cuda: ") + e.what());
            device.cuda = false;
            device.note = std::string(e.what()) + ": using the CPU";
            print_warning(device.quiet, device.note);
        }
    }
#endif
    return make_cpu_backend(poses, pool);
}

namespace {
std::atomic<int> g_stop_signal{0};
void on_stop_signal(int sig) {
    g_stop_signal.store(sig);
}
}  // namespace

const std::atomic<int>& stop_signal() {
    return g_stop_signal;
}

void install_stop_handlers() {
    struct sigaction sa = {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

void print_warning(bool quiet, const std::string& text) {
    if (!quiet) std::fprintf(stderr, "Warning: %s\n", text.c_str());
}

GivenFlags given_flags(const CLI::App& cmd) {
    GivenFlags given;
    for (const CLI::Option* o : cmd.get_options())
        if (o->count() > 0) given.insert(o->get_name());
    return given;
}

int report_interrupted(int signal, size_t files_kept) {
    std::fprintf(stderr, "Interrupted (%s): %zu complete output file(s) kept, no partial file\n",
                 signal == SIGTERM ? "SIGTERM" : "SIGINT", files_kept);
    return 128 + signal;
}

}  // namespace kb

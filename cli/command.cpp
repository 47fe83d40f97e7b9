#include "cli/command.h"

#include <csignal>
#include <cstdio>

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

Timeline timeline_for(const TimingSettings& s, size_t keyframes) {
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
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
            text.append(buf, n);
            if (text.size() > (size_t(1) << 24)) {
                std::fclose(f);
                throw InputError(s.times_file + ": times file is over 16 MiB");
            }
        }
        std::fclose(f);
        times = parse_times(text, s.times_file);
    }
    return make_timeline(keyframes, s.duration, times, s.fps);
}

void add_scheme_option(CLI::App& cmd, std::string& scheme) {
    std::string names;
    for (const auto& n : scheme_names()) names += (names.empty() ? "" : ", ") + n;
    cmd.add_option("--scheme", scheme, "Interpolation: " + names)->capture_default_str();
}

Scheme scheme_for(const std::string& name) {
    if (auto scheme = parse_scheme(name)) return *scheme;
    std::string names;
    for (const auto& n : scheme_names()) names += " " + n;
    throw InputError("--scheme " + name + ": unknown scheme (one of:" + names + ")");
}

DeviceChoice choose_device(const std::string& device, int cuda_block) {
    DeviceChoice choice;
    choice.cuda_block = cuda_block;
    if (cuda_block < 32 || cuda_block > 1024 || cuda_block % 32 != 0)
        throw InputError("--cuda-block " + std::to_string(cuda_block) +
                         ": threads per block must be a multiple of 32 from 32 to 1024");
    if (device == "cpu") {
        choice.note = "--device cpu";
        return choice;
    }
#ifdef KEYBAKE_HAS_CUDA
    // cuda: the whole check (a context, the kernel image) before any input is read. auto:
    // only the count here, which needs no context; make_backend falls back if the rest fails.
    choice.required = device == "cuda";
    CudaDeviceStatus status;
    if (choice.required)
        status = probe_cuda_device();
    else
        status.usable = cuda_device_count(&status.reason) > 0;
    if (status.usable) {
        choice.cuda = true;
        choice.note = choice.required ? "--device cuda" : "a CUDA device answered";
        return choice;
    }
    if (choice.required)
        throw UnavailableError("--device cuda: no usable CUDA device: " + status.reason);
    choice.note = "no usable CUDA device, using the CPU: " + status.reason;
    return choice;
#else
    if (device == "cuda")
        throw UnavailableError(
            "--device cuda: this keybake was built without the CUDA backend (nvcc was not found "
            "at build time)");
    choice.note = "built without CUDA: using the CPU";
    return choice;
#endif
}

std::unique_ptr<Backend> make_backend(DeviceChoice& device, const PoseSet& poses,
                                      ThreadPool& pool) {
#ifdef KEYBAKE_HAS_CUDA
    if (device.cuda) {
        CudaOptions options;
        options.block = device.cuda_block;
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

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace kb

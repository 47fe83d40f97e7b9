#pragma once
// The pieces every command shares: how a command registers itself with the parser, the
// timing/scheme/device options, and the turning of those options into core objects.
#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/backend.h"
#include "core/schemes.h"
#include "core/timeline.h"

namespace kb {

class ThreadPool;

// A subcommand: its parser node and what runs when it was the one given. The settings it
// fills live inside `run` (captured), so nothing outlives main().
struct Command {
    CLI::App* app;
    std::function<int()> run;
};

Command add_bake_command(CLI::App& app);
Command add_info_command(CLI::App& app);
Command add_bench_command(CLI::App& app);  // cli/bench_command.cpp
#ifdef KEYBAKE_HAS_RENDER
Command add_render_command(CLI::App& app);  // cli/render_command.cpp
#endif

// --fps --duration --times --times-file --frames (SPEC §3)
struct TimingSettings {
    double fps = 30;
    double duration = 0;  // <= 0: 0.2 s per keyframe interval
    std::string times, times_file, frames;
};
void add_timing_options(CLI::App& cmd, TimingSettings& s);
Timeline timeline_for(const TimingSettings& s, size_t keyframes);

// --scheme NAME
void add_scheme_option(CLI::App& cmd, std::string& scheme);
Scheme scheme_for(const std::string& name);

// --device auto|cpu|cuda: the device a command may use and why (for --json).
struct DeviceChoice {
    bool cuda = false;
    std::string note;
    bool required = false;  // --device cuda: never fall back to the CPU
    int cuda_block = 256;   // --cuda-block: threads per block
    bool quiet = false;     // no warning when make_backend falls back to the CPU
};
// auto: CUDA when built in and device 0 answers, else the CPU, with the reason in `note`.
// Throws InputError for a bad cuda_block, UnavailableError (exit 3) for cuda when the build
// has no CUDA or no device is usable, saying what is missing.
DeviceChoice choose_device(const std::string& device, int cuda_block = 256);
// The backend for that choice, blending the pose set (which must outlive it). When the
// poses do not fit in device memory: with auto, the CPU backend (device.cuda and .note
// updated, a warning printed unless device.quiet); with cuda, UnavailableError.
std::unique_ptr<Backend> make_backend(DeviceChoice& device, const PoseSet& poses, ThreadPool& pool);

// SIGINT/SIGTERM set this (the one piece of process-wide state); long loops poll it and
// unwind, so unfinished outputs are discarded by their owners.
const std::atomic<int>& stop_signal();
void install_stop_handlers();

void print_warning(bool quiet, const std::string& text);
double seconds_since(std::chrono::steady_clock::time_point start);

}  // namespace kb

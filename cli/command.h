#pragma once
// The pieces every command shares: how a command registers itself with the parser, the
// timing and scheme options, the backend, signals and messages. Checking flag values is
// cli/options.h.
#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/options.h"
#include "core/backend.h"
#include "core/stopwatch.h"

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

// What a run polls while it works: `cancel` (non-zero: stop; the CLI's is stop_signal()) and
// `poll`, called after each frame on the run's thread (Python checks Ctrl-C there and sets
// its own `cancel`).
struct RunHooks {
    const std::atomic<int>* cancel = nullptr;
    std::function<void()> poll = {};
};

// A run stopped by `cancel`: its complete outputs are kept, no partial file is left.
struct Interrupted {
    int signal;
    size_t files_kept;
};

// keybake bake as a function: checks the flags, reads s.inputs (or takes `poses` when the
// caller has them: Python's keybake.write), bakes and writes, and returns the --json summary
// (with --dry-run, the dry run's, writing nothing). Prints the summary line, warnings and
// progress on stderr unless s.quiet; the text dry run on stdout unless s.json; never the JSON.
// Throws InputError, UnavailableError, OutputError, Interrupted.
nlohmann::json run_bake(const BakeFlags& s, PoseSet* poses, const RunHooks& hooks);

#ifdef KEYBAKE_HAS_RENDER
struct RenderFlags;
// keybake render as a function, as run_bake (cli/render_command.cpp; Python's keybake.render).
nlohmann::json run_render(const RenderFlags& s, PoseSet* poses, const RunHooks& hooks);
#endif

// The backend for that choice, blending the pose set (which must outlive it) by `scheme`
// (how many keyframes a streamed set keeps on the device). When the poses do not fit in
// device memory: with auto, the CPU backend (device.cuda and .note updated, a warning printed
// unless device.quiet); with cuda, UnavailableError.
std::unique_ptr<Backend> make_backend(DeviceChoice& device, const PoseSet& poses, ThreadPool& pool,
                                      Scheme scheme);

// SIGINT/SIGTERM set this (the one piece of process-wide state); long loops poll it and
// unwind, so unfinished outputs are discarded by their owners.
const std::atomic<int>& stop_signal();
void install_stop_handlers();

void print_warning(bool quiet, const std::string& text);

// This process's peak resident memory so far, MiB (VmHWM of /proc/self/status: since exec,
// unlike getrusage, which counts the parent's pages a forked child started with); 0 where
// unknown. --json reports it as "peak_memory_mib".
double peak_memory_mib();

// The long names ("--threads") of the options given on `cmd`'s command line.
GivenFlags given_flags(const CLI::App& cmd);

// The one message for an interrupted run ("Interrupted (SIGINT): 3 complete output file(s)
// kept, no partial file"); returns its exit code, 128 + signal.
int report_interrupted(int signal, size_t files_kept);

// --dry-run of bake and render: the keyframes in order with their times (text: one line
// each; JSON: [{"index", "time", "path"}]) and the outputs (text: "outputs (N): first ...
// last", then "dry run: nothing was written").
void print_dry_run_keyframes(const PoseSet& poses, const Timeline& timeline);
void print_dry_run_outputs(const std::vector<std::string>& outputs);
// "keyframe window: 3 of 60 keyframes held at once (bezier2: ...)", for a streamed set.
void print_dry_run_window(const PoseSet& poses, Scheme scheme);
nlohmann::json dry_run_keyframes_json(const PoseSet& poses, const Timeline& timeline);

// --fps --duration --times --times-file --frames, and --scheme, on a subcommand.
void add_timing_options(CLI::App& cmd, TimingSettings& s);
void add_scheme_option(CLI::App& cmd, std::string& scheme);

}  // namespace kb

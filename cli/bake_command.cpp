// keybake bake: inputs -> pose set -> timeline -> backend -> sink.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/schemes.h"
#include "core/thread_pool.h"
#include "io/frame_files.h"
#include "io/frame_pattern.h"
#include "io/inputs.h"
#include "io/output_formats.h"
#include "io/output_lock.h"

namespace kb {

namespace {

// "16..19" or "0..2, 58..59": the keyframes `weighed` (in increasing order) as runs.
std::string key_runs(const std::vector<size_t>& weighed) {
    std::string text;
    for (size_t i = 0; i < weighed.size();) {
        size_t j = i;
        while (j + 1 < weighed.size() && weighed[j + 1] == weighed[j] + 1) ++j;
        if (!text.empty()) text += ", ";
        text += std::to_string(weighed[i]);
        if (j > i) text += ".." + std::to_string(weighed[j]);
        i = j + 1;
    }
    return text;
}

// --dry-run: what a run would read and write, writing nothing; prints it unless `json` (the
// summary, returned either way). `time`: --time (NaN when not given).
// `windowed`: the output is made of blended frames (a glTF writes every keyframe instead),
// which weigh the keyframes `weighed`: a streamed run reads the positions of those only.
nlohmann::json dry_run(bool json, const PoseSet& poses, const Timeline& timeline, FrameRange range,
                       double time, Scheme scheme, const std::vector<std::string>& outputs,
                       bool windowed, const std::vector<size_t>& weighed) {
    nlohmann::json j = {
        {"dry_run", true},
        {"keyframes", dry_run_keyframes_json(poses, timeline)},
        {"frames", range.count()},
        {"first_frame", range.first},
        {"last_frame", range.last - 1},
        {"total_frames", timeline.frame_count()},
        {"fps", timeline.fps},
        {"scheme", scheme_name(scheme)},
        {"peak_memory_mib", peak_memory_mib()},
        {"keyframe_window", windowed
                                ? nlohmann::json(scheme_support(scheme, poses.keyframe_count()))
                                : nlohmann::json()},
        {"keyframes_weighed", windowed ? nlohmann::json(weighed) : nlohmann::json()},
        {"vertices", poses.vertex_count()},
        {"faces", poses.face_count()},
        {"outputs", outputs}};
    if (!std::isnan(time)) j["time"] = time;
    if (json) return j;
    print_dry_run_keyframes(poses, timeline);
    if (!std::isnan(time))
        std::printf("the pose at t=%.6g s (--time), scheme %s\n", time, scheme_name(scheme));
    else
        std::printf("frames %lld..%lld (%lld of %lld) at %.6g fps, scheme %s\n",
                    (long long)range.first, (long long)range.last - 1, (long long)range.count(),
                    (long long)timeline.frame_count(), timeline.fps, scheme_name(scheme));
    if (windowed) {
        print_dry_run_window(poses, scheme);
        std::printf("keyframes these frames weigh: %s (%zu of %zu)%s\n", key_runs(weighed).c_str(),
                    weighed.size(), poses.keyframe_count(),
                    poses.streamed() && weighed.size() < poses.keyframe_count()
                        ? "; a run reads the others for their topology only"
                        : "");
    } else
        std::printf(
            "keyframe window: none (glTF writes every keyframe as a morph target, "
            "reading them one per thread)\n");
    print_dry_run_outputs(outputs);
    return j;
}

// The frames of this run: --time's one (checked against the keyframe times), or --frames'.
FrameRange run_frames(const BakeFlags& s, const Timeline& timeline) {
    if (std::isnan(s.time)) return frame_range_for(s.timing, timeline.frame_count());
    check_key_time("--time", s.time, timeline);
    return {0, 1};
}

// The bake loop's context for them: with --time, its one frame is the pose at that time.
BakeContext run_context(const PoseSet& poses, const BakeFlags& s, const Timeline& timeline,
                        Scheme scheme, FrameRange range) {
    BakeContext context{poses, timeline, scheme, range};
    if (!std::isnan(s.time))
        context.frame_at = [&s, &timeline, scheme](int64_t) -> FrameWeights {
            return {s.time, scheme_weights(scheme, timeline.key_times, s.time)};
        };
    return context;
}

// The poses no frame of this run weighs (a slice's, --time's), whose check may go on while
// it bakes; empty when it weighs every pose, or when its timing does not read (the run says
// why, after the poses).
std::vector<bool> unread_poses(const BakeFlags& s, Scheme scheme, size_t keys) {
    if (keys < 3) return {};
    try {
        const Timeline timeline = timeline_for(s.timing, keys);
        const FrameRange range = run_frames(s, timeline);
        if (range.count() == timeline.frame_count() && std::isnan(s.time)) return {};
        const PoseSet none;
        std::vector<bool> unread(keys);
        const std::vector<KeyUse> uses =
            key_uses(run_context(none, s, timeline, scheme, range), keys);
        for (size_t k = 0; k < keys; ++k) unread[k] = uses[k].first < 0;
        return unread;
    } catch (const InputError&) {
        return {};
    }
}

// A run whose check of the poses it does not read found one not as pose 0 (or had not
// ended when the run failed, and then did): done again, every pose checked first (those it
// does not read for their topology, as a slice checks them).
struct CheckAgain {};

// The run once the poses are read: what is checked before the bake, the bake, the summary.
nlohmann::json bake_checked(const BakeFlags& s, PoseSet& poses, const RunHooks& run_hooks,
                            std::chrono::steady_clock::time_point start, ThreadPool& pool,
                            BakePlan& plan, DeviceChoice& device, std::vector<std::string>& notes,
                            std::vector<std::string>& warnings, std::unique_ptr<FrameSink>& sink) {
    const Scheme scheme = plan.scheme;
    // Every keyframe read from the files, by the window or by the glTF writer (--json).
    std::shared_ptr<const CountingKeySource> reads = count_reads(poses);
    choose_texture(poses, s.texture, s.no_texture, warnings);
    if (poses.keyframe_count() < 2)
        throw InputError("at least 2 keyframes are needed to bake, got " +
                         std::to_string(poses.keyframe_count()) +
                         " (keybake render draws a single pose)");
    Timeline timeline = timeline_for(s.timing, poses.keyframe_count());
    const bool at_time = !std::isnan(s.time);  // --time: one frame at that time
    FrameRange range = run_frames(s, timeline);
    check_one_frame_per_file(*plan.format, s.output, plan.sink.pattern, range.count(),
                             "or --frames F, or --time T, for one frame");
    if (plan.sink.pattern) check_frame_field_fits(*plan.sink.pattern, range.last - 1, s.output);
    double read_seconds = seconds_since(start);
    if (s.dry_run) {
        std::vector<size_t> weighed;
        if (plan.format->blended) {
            const std::vector<KeyUse> uses =
                key_uses(run_context(poses, s, timeline, scheme, range));
            for (size_t k = 0; k < uses.size(); ++k)
                if (uses[k].first >= 0) weighed.push_back(k);
        }
        return dry_run(s.json, poses, timeline, range, s.time, scheme,
                       output_names(*plan.format, s.output, plan.sink.pattern, range),
                       plan.format->blended, weighed);
    }

    // Frame files already there: kept (--skip-existing), refused (-n), or left from an
    // earlier, longer run past this animation's last frame (reported; --clean removes them).
    std::map<int64_t, std::string> existing;
    if (plan.sink.pattern) existing = existing_frame_files(*plan.sink.pattern);
    if (s.no_overwrite)
        for (const std::string& name :
             output_names(*plan.format, s.output, plan.sink.pattern, range))
            if (std::filesystem::exists(name))
                throw OutputError(name +
                                  ": exists, and -n/--no-overwrite keeps it (-y replaces it, "
                                  "--skip-existing writes only the missing frames)");
    std::vector<std::string> stale;
    for (const auto& [frame, name] : existing)
        if (frame >= timeline.frame_count()) stale.push_back(name);
    int64_t kept = 0;
    if (s.skip_existing)
        for (const auto& [frame, name] : existing)
            kept += frame >= range.first && frame < range.last;

    std::unique_ptr<Backend> backend = make_backend(device, poses, pool, scheme);
    Progress progress(!s.quiet && isatty(2), "baking");
    BakeHooks hooks;
    hooks.cancel = run_hooks.cancel;
    hooks.progress = [&](int64_t done, int64_t total) {
        progress.update(done, total);
        if (run_hooks.poll) run_hooks.poll();
    };

    BakeTimings timings;
    try {
        BakeContext context = run_context(poses, s, timeline, scheme, range);
        context.cancel = run_hooks.cancel;
        if (s.skip_existing) context.skip = [&](int64_t f) { return existing.count(f) > 0; };
        timings = bake(context, *backend, *sink, hooks);
    } catch (const Cancelled& c) {
        progress.clear();
        if (poses.later_check) poses.later_check->abandon();  // its frames are not committed
        throw Interrupted{c.signal, sink->outputs().size()};
    }
    progress.clear();
    warnings.insert(warnings.end(), notes.begin(), notes.end());
    if (!stale.empty() && s.clean) {
        for (const std::string& name : stale) std::filesystem::remove(name);
    } else if (!stale.empty()) {
        warnings.push_back(std::to_string(stale.size()) + " frame file(s) of " + s.output +
                           " from an earlier run lie past this animation's last frame " +
                           std::to_string(timeline.frame_count() - 1) + " (" + stale.front() +
                           (stale.size() > 1 ? " ... " + stale.back() : "") +
                           "): --clean removes them");
    }
    for (const auto& w : warnings) print_warning(s.quiet, w);
    double total = seconds_since(start);

    if (!s.quiet && at_time)
        std::fprintf(stderr,
                     "Baked the pose at t=%.6g s of %zu vertices from %zu keyframes with %s on %s "
                     "in %.2f s -> %s\n",
                     s.time, poses.vertex_count(), poses.keyframe_count(), scheme_name(scheme),
                     backend->name().c_str(), total, s.output.c_str());
    else if (!s.quiet)
        std::fprintf(stderr,
                     "Baked frames %lld..%lld (%lld of %lld) of %zu vertices from %zu keyframes "
                     "with %s on %s (%d threads) in %.2f s -> %s%s\n",
                     (long long)range.first, (long long)range.last - 1, (long long)range.count(),
                     (long long)timeline.frame_count(), poses.vertex_count(),
                     poses.keyframe_count(), scheme_name(scheme), backend->name().c_str(),
                     pool.thread_count(), total, s.output.c_str(),
                     kept ? (" (" + std::to_string(kept) + " already there, kept)").c_str() : "");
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
        {"kept_existing", kept},
        {"texture_coordinates", poses.has_uvs()},
        {"texture", poses.texture},
        {"stale_frames", s.clean ? 0 : stale.size()},
        {"cleaned", s.clean ? stale.size() : 0},
        {"warnings", warnings},
        {"peak_memory_mib", peak_memory_mib()},
        {"keyframe_window",
         {{"streamed", poses.streamed()},
          {"support", scheme_support(scheme, poses.keyframe_count())},
          {"read", reads ? reads->count() : timings.keys_read},
          {"checked_whole",
           poses.streamed() ? nlohmann::json(poses.streamed_checked_whole) : nlohmann::json()},
          {"checked_while_baking",
           poses.streamed() ? nlohmann::json(poses.streamed_checked_later) : nlohmann::json()},
          // The window's, when one ran (the glTF writer reads on its own).
          {"held_peak",
           sink->needs_positions() ? nlohmann::json(timings.keys_peak) : nlohmann::json()}}},
        {"seconds",
         {{"read", read_seconds},
          {"blend", timings.blend},
          {"write", timings.write},
          {"total", total}}}};
    if (at_time) j["time"] = s.time;
    return j;
}

nlohmann::json bake_once(const BakeFlags& s, PoseSet* given_poses, const RunHooks& run_hooks,
                         std::chrono::steady_clock::time_point start, ThreadPool& pool,
                         BakePlan& plan, DeviceChoice& device, std::vector<std::string>& notes,
                         bool check_later) {
    const Scheme scheme = plan.scheme;
    notes.clear();
    std::unique_ptr<FrameSink> sink;
    if (!s.dry_run) sink = plan.format->make_sink(plan.sink);

    std::vector<std::string> warnings;
    PoseSet read;
    if (!given_poses) {
        std::vector<std::string> own = {s.output};  // this run's outputs are never its inputs
        if (plan.format->companion) own.push_back(plan.format->companion(s.output));
        const std::vector<std::string> paths = input_paths(s.inputs, s.ext, own);
        // The poses no frame weighs, when the output is made of blended frames (glTF reads
        // every keyframe for its morph targets): checked for their topology only, while the
        // bake runs when the sink holds its commits (not when the run is done again).
        std::vector<bool> unread;
        if (!s.dry_run && plan.format->blended) unread = unread_poses(s, scheme, paths.size());
        // Streamed: outputs made of blended frames read the keyframes as the window needs
        // them (core/key_window.h); glTF reads each once as it writes its morph target
        // (twice with --compress), one per pool thread at a time.
        read = load_slice_poses(paths, pool, warnings, unread,
                                check_later && sink && sink->holds_commits());
    }
    PoseSet& poses = given_poses ? *given_poses : read;
    try {
        return bake_checked(s, poses, run_hooks, start, pool, plan, device, notes, warnings, sink);
    } catch (const Interrupted&) {
        throw;
    } catch (...) {
        // Stopped meanwhile: the error as it is (the check is not finished for it).
        if (poses.later_check && !poses.later_check->settle(run_hooks.cancel) &&
            !(run_hooks.cancel && run_hooks.cancel->load()))
            throw CheckAgain{};
        throw;
    }
}

}  // namespace

nlohmann::json run_bake(const BakeFlags& s, PoseSet* given_poses, const RunHooks& run_hooks) {
    auto start = std::chrono::steady_clock::now();
    ThreadPool pool(s.threads);

    // Everything that can be checked before reading the poses is checked first.
    BakePlan plan = plan_bake(s);
    DeviceChoice device = choose_device(s.device, s.cuda_block);
    device.quiet = s.quiet;
    std::vector<std::string> notes;
    plan.sink.notes = &notes;
    plan.sink.pool = &pool;  // glTF reads its keyframes on it
    // One run per output at a time (exit 1 naming the holder). A frame pattern locks only
    // the frames --frames selects, so the slices of a farm split run side by side.
    std::optional<OutputLock> lock;
    if (!s.dry_run) {
        FrameRange frames = plan.sink.pattern
                                ? frame_range_for(s.timing, INT64_MAX)  // clipped later
                                : FrameRange{0, INT64_MAX};
        lock.emplace(s.output, frames.first, frames.last);
    }
    // A slice into a sink that holds its commits checks the poses it never reads while it
    // bakes; when one of them is not as pose 0, or the run fails before that check ends and
    // it then finds one, the run is done again as a whole run is: every pose checked first.
    for (bool check_later = !given_poses && !s.dry_run;; check_later = false) {
        try {
            return bake_once(s, given_poses, run_hooks, start, pool, plan, device, notes,
                             check_later);
        } catch (const CheckAgain&) {
        }
    }
}

Command add_bake_command(CLI::App& app) {
    auto s = std::make_shared<BakeFlags>();
    CLI::App* cmd = app.add_subcommand("bake", "Interpolate the poses and write the animation");
    cmd->add_option("POSE", s->inputs, "Pose files, directories (natural order) or @list.txt")
        ->required();
    cmd->add_option("-o,--output", s->output, output_examples(OutputCommand::bake, " | ", " | "))
        ->required();
    cmd->add_option("--ext", s->ext,
                    "The pose type read from directories (ply, off, obj, stl, om) when one holds "
                    "several");
    add_scheme_option(*cmd, s->scheme);
    cmd->add_option("--device", s->device, "auto, cpu or cuda")->capture_default_str();
    cmd->add_option("--threads", s->threads, "CPU threads (default: every core)");
    cmd->add_option("--cuda-block", s->cuda_block,
                    "CUDA threads per block: a multiple of 32, 32 to 1024")
        ->capture_default_str();
    cmd->add_flag("--json", s->json, "Print a one-object JSON summary to stdout");
    cmd->add_flag("-q,--quiet", s->quiet, "No messages except errors");
    cmd->add_flag("-y,--overwrite", s->overwrite, "Replace existing outputs (the default)");
    cmd->add_flag("-n,--no-overwrite", s->no_overwrite,
                  "Refuse (exit 1) when an output file already exists");
    cmd->add_flag("--skip-existing", s->skip_existing,
                  "One file per frame: keep the frame files already there (complete: writes "
                  "are atomic) and write only the missing ones; resumes an interrupted bake");
    cmd->add_flag("--clean", s->clean,
                  "One file per frame: remove files of the pattern past the animation's last "
                  "frame (left by an earlier, longer run)");
    cmd->add_flag(
        "--dry-run", s->dry_run,
        "Print the keyframes with their times, those the frames weigh, the frames and the "
        "output names; write nothing (with --json: as JSON)");
    add_timing_options(*cmd, s->timing);
    cmd->add_option("--time", s->time,
                    "Bake the pose at this time in seconds to one mesh file (-o still.ply)")
        ->group("Timing");
    cmd->add_flag("--ascii", s->ascii, "ASCII PLY instead of binary little-endian")
        ->group("Mesh output");
    cmd->add_option("--texture", s->texture,
                    "Base colour texture for the outputs (PNG or JPEG; other formats are "
                    "converted to PNG by the renderer plugin), instead of the one(s) the poses "
                    "name")
        ->group("Appearance");
    cmd->add_flag("--no-texture", s->no_texture, "Write neither texture coordinates nor a texture")
        ->group("Appearance");
    cmd->add_option("--gltf-curve", s->gltf_curve,
                    "sampled (LINEAR key per frame) or exact (CUBICSPLINE at segment boundaries)")
        ->capture_default_str()
        ->group("glTF output");
    cmd->add_option("--sparse", s->sparse, "Sparse morph targets: auto (when smaller), on, off")
        ->capture_default_str()
        ->group("glTF output");
    cmd->add_flag("--compress", s->compress,
                  "Quantize + meshopt-compress (KHR_mesh_quantization, EXT_meshopt_compression)")
        ->group("glTF output");
    cmd->add_option("--up", s->up, "Up axis of the poses: y, or z (Blender); glTF is written Y-up")
        ->capture_default_str()
        ->group("glTF output");
    return {cmd, [s, cmd] {
                s->given = given_flags(*cmd);
                s->timing.duration_given = s->given.count("--duration") > 0;
                install_stop_handlers();
                try {
                    nlohmann::json j = run_bake(*s, nullptr, {&stop_signal()});
                    if (s->json) std::printf("%s\n", j.dump().c_str());
                } catch (const Interrupted& i) {
                    return report_interrupted(i.signal, i.files_kept);
                }
                return 0;
            }};
}

}  // namespace kb

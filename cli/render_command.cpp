// keybake render: inputs -> pose set -> timeline -> backend -> the renderer plugin -> PNG/GIF.
// The renderer (OSMesa + OpenImageIO, hundreds of shared libraries) lives in keybake-render.so
// beside the binary and is loaded only here, so bake and info stay small and fast.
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
#include "cli/render_options.h"
#include "cli/review_page.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/schemes.h"
#include "core/thread_pool.h"
#include "io/frame_files.h"
#include "io/frame_pattern.h"
#include "io/inputs.h"
#include "io/output_formats.h"
#include "io/output_lock.h"
#include "render/plugin_loader.h"
#include "render/render_job.h"

namespace kb {

namespace {

// --dry-run: the keyframes, the frames and the files a run would write; nothing is written
// and no renderer is loaded.
nlohmann::json render_dry_run(const RenderFlags& s, const RenderJob& job, const PoseSet& poses,
                              const Timeline& timeline, int64_t total_frames,
                              const std::vector<std::string>& outputs) {
    const char* what = s.turntable > 0 ? "turntable" : job.still ? "still" : "sequence";
    nlohmann::json j = {{"dry_run", true},
                        {"keyframes", dry_run_keyframes_json(poses, timeline)},
                        {"render", what},
                        {"frames", job.format.empty() ? 0 : job.range.count()},
                        {"first_frame", job.range.first},
                        {"last_frame", job.range.last - 1},
                        {"total_frames", total_frames},
                        {"fps", timeline.fps},
                        {"scheme", scheme_name(job.scheme)},
                        {"width", s.width},
                        {"height", s.height},
                        {"vertices", poses.vertex_count()},
                        {"faces", poses.face_count()},
                        {"outputs", outputs}};
    if (s.json) return j;
    print_dry_run_keyframes(poses, timeline);
    std::printf("%s: frames %lld..%lld (%lld of %lld) at %dx%d, scheme %s\n", what,
                (long long)job.range.first, (long long)job.range.last - 1,
                (long long)job.range.count(), (long long)total_frames, s.width, s.height,
                scheme_name(job.scheme));
    print_dry_run_window(poses, job.scheme);
    print_dry_run_outputs(outputs);
    return j;
}

}  // namespace

nlohmann::json run_render(const RenderFlags& s, PoseSet* given_poses, const RunHooks& run_hooks) {
    auto start = std::chrono::steady_clock::now();

    // Everything that can be checked before reading the poses is checked first.
    RenderJob job = plan_render(s);
    DeviceChoice device = choose_device(s.device);
    // One run per output at a time; a frame pattern locks only the frames of --frames (farm
    // slices run side by side), a contact sheet is one file for the whole run.
    std::optional<OutputLock> lock;
    RenderEntry render = nullptr;
    if (!s.dry_run) {
        FrameRange frames = job.pattern && s.contact_sheet.empty()
                                ? frame_range_for(s.timing, INT64_MAX)
                                : FrameRange{0, INT64_MAX};
        lock.emplace(s.output.empty() ? s.contact_sheet : s.output, frames.first, frames.last);
        render = reinterpret_cast<RenderEntry>(
            render_plugin_symbol(kRenderEntryName));  // a missing renderer fails fast (exit 3)
    }

    ThreadPool pool(s.threads);
    std::vector<std::string> warnings;
    PoseSet read;
    if (!given_poses)
        read = load_poses_streamed(
            input_paths(s.inputs, s.ext, {s.output, s.contact_sheet, s.html}), pool, warnings);
    PoseSet& poses = given_poses ? *given_poses : read;
    if (poses.keyframe_count() > 0 && poses.face_count() == 0)
        throw InputError(poses.names[0] +
                         ": keybake render draws faces; the poses are a point cloud (no faces)");
    choose_texture(poses, "", s.no_texture, warnings);
    Timeline timeline = timeline_for(s.timing, poses.keyframe_count());
    const int64_t count = timeline.frame_count();
    fit_render_to_poses(job, s, poses, timeline);
    if (job.pattern) check_frame_field_fits(*job.pattern, job.range.last - 1, s.output);
    double read_seconds = seconds_since(start);
    const int64_t total_frames = s.turntable > 0 ? s.turntable : job.still ? 1 : count;
    std::vector<std::string> outputs;
    if (!job.format.empty())
        outputs = output_names(*find_output_format(job.output_path, OutputCommand::render),
                               job.output_path, job.pattern, job.range);
    if (!s.contact_sheet.empty()) outputs.push_back(s.contact_sheet);
    if (!s.html.empty()) outputs.push_back(s.html);
    if (s.dry_run) return render_dry_run(s, job, poses, timeline, total_frames, outputs);
    // --skip-existing: frame images already there (complete: writes are atomic) are kept.
    std::map<int64_t, std::string> existing;
    if (s.skip_existing) existing = existing_frame_files(*job.pattern);
    int64_t kept = 0;
    for (const auto& [frame, name] : existing)
        kept += frame >= job.range.first && frame < job.range.last;
    if (kept) job.skip = [&](int64_t f) { return existing.count(f) > 0; };

    std::unique_ptr<Backend> backend = make_backend(device, poses, pool, job.scheme);
    job.poses = &poses;
    job.timeline = &timeline;
    job.backend = backend.get();
    job.cancel = run_hooks.cancel;
    Progress progress(!s.quiet && isatty(2), "rendering");
    job.progress = [&](int64_t done, int64_t total) {
        progress.update(done, total);
        if (run_hooks.poll) run_hooks.poll();
    };
    RenderReport report;
    render(render_abi(), job, report);
    progress.clear();
    if (report.cancelled) throw Interrupted{report.cancelled, report.outputs.size()};
    warnings.insert(warnings.end(), report.warnings.begin(), report.warnings.end());
    for (const auto& w : warnings) print_warning(s.quiet, w);
    const int64_t frames = job.format.empty() ? 0 : job.range.count() - kept;
    const std::string rate =
        std::to_string(job.video.rate.num) + "/" + std::to_string(job.video.rate.den);
    const bool video = is_video_format(job.format);
    const VideoCodec* codec = video ? find_video_codec(job.video.codec) : nullptr;
    const int crf = codec ? (job.video.crf >= 0 ? job.video.crf : codec->crf_default) : -1;
    if (!s.html.empty()) {
        // The review page: written last, beside the outputs it shows.
        ReviewPage page;
        page.path = s.html;
        page.format = job.format;
        page.contact_sheet = s.contact_sheet;
        // Every frame of the range, those kept by --skip-existing too.
        page.outputs = output_names(*find_output_format(job.output_path, OutputCommand::render),
                                    job.output_path, job.pattern, job.range);
        VideoRate r = video_rate(timeline.fps);
        page.fps_num = r.num > 0 ? r.num : int(std::lround(timeline.fps));
        page.fps_den = r.num > 0 ? r.den : 1;
        page.width = s.width;
        page.height = s.height;
        page.frames = frames;
        page.title = "keybake review: " + std::filesystem::path(s.output).filename().string();
        auto num = [](double v, const char* unit) {
            char b[64];
            std::snprintf(b, sizeof b, "%.3f%s", v, unit);
            return std::string(b);
        };
        std::string inputs, times;
        for (size_t k = 0; k < poses.names.size(); ++k) {
            inputs += (k ? ", " : "") + poses.names[k];
            times += (k ? ", " : "") + num(timeline.key_times[k], "");
        }
        const char* what = s.turntable > 0 ? "turntable" : job.still ? "still" : "sequence";
        page.summary = {
            {"inputs", std::to_string(poses.keyframe_count()) + " keyframes: " + inputs},
            {"keyframe times (s)", times},
            {"scheme", scheme_name(job.scheme)},
            {"render",
             std::string(what) +
                 (s.turntable > 0 ? " of " + std::to_string(s.turntable) + " frames" : "")},
            {"frames", std::to_string(frames) + " (" + std::to_string(job.range.first) + " to " +
                           std::to_string(job.range.last - 1) + " of " +
                           std::to_string(total_frames) + ")"},
            {"frame rate", num(timeline.fps, " fps") + (video ? " (" + rate + ")" : "")},
            {"size", std::to_string(s.width) + " x " + std::to_string(s.height) + ", " +
                         std::to_string(report.samples) + " samples"},
            {"mesh", std::to_string(poses.vertex_count()) + " vertices, " +
                         std::to_string(report.triangles) + " triangles"},
            {"output", s.output},
        };
        if (video)
            page.summary.push_back({"video", job.video.codec + " yuv" +
                                                 std::string(job.video.alpha ? "a" : "") +
                                                 "420p BT.709, CRF " + std::to_string(crf) + ", " +
                                                 report.video_encoder});
        page.summary.push_back(
            {"device", std::string(backend->name()) + "; " + report.gl_renderer});
        page.summary.push_back(
            {"timings",
             "read " + num(read_seconds, " s") + ", framing " + num(report.bounds_seconds, " s") +
                 ", blend " + num(report.blend_seconds, " s") + ", render " +
                 num(report.render_seconds, " s") + ", encode " + num(report.encode_seconds, " s") +
                 " (on workers), total " + num(seconds_since(start), " s") + ", " +
                 num(frames / std::max(1e-9, seconds_since(start)), " frames/s")});
        write_review_page(page);
        report.outputs.push_back(s.html);
    }
    double total = seconds_since(start);

    if (!s.quiet && !s.output.empty())
        std::fprintf(stderr,
                     "Rendered %lld frame(s) of %zu vertices at %dx%d (%d samples) with %s in "
                     "%.2f s (render %.2f s, encode %.2f s on workers) -> %s%s%s%s\n",
                     (long long)frames, poses.vertex_count(), s.width, s.height, report.samples,
                     report.gl_renderer.c_str(), total, report.render_seconds,
                     report.encode_seconds, s.output.c_str(),
                     kept ? (" (" + std::to_string(kept) + " already there, kept)").c_str() : "",
                     s.contact_sheet.empty() ? "" : ", and the contact sheet -> ",
                     s.contact_sheet.c_str());
    else if (!s.quiet)  // a contact sheet alone: its cells, not the frame size
        std::fprintf(stderr,
                     "Rendered a contact sheet of %zu keyframe(s) of %zu vertices in %s cells with "
                     "%s in %.2f s -> %s\n",
                     poses.keyframe_count(), poses.vertex_count(), s.sheet_cell.c_str(),
                     report.gl_renderer.c_str(), total, s.contact_sheet.c_str());
    nlohmann::json j = {
        {"frames", frames},
        {"first_frame", job.range.first},
        {"total_frames", total_frames},
        {"kept_existing", kept},
        {"turntable", s.turntable},
        {"width", s.width},
        {"height", s.height},
        {"samples", report.samples},
        {"vertices", poses.vertex_count()},
        {"faces", poses.face_count()},
        {"triangles", report.triangles},
        {"keyframes", poses.keyframe_count()},
        {"inputs", poses.names},
        {"fps", timeline.fps},
        {"scheme", scheme_name(job.scheme)},
        {"device", backend->name()},
        {"device_note", device.note},
        {"threads", pool.thread_count()},
        {"gl_version", report.gl_version},
        {"gl_renderer", report.gl_renderer},
        {"gl_profile", report.core_profile ? "core" : "compatibility"},
        {"outputs", report.outputs},
        {"warnings", warnings},
        {"label", s.label},
        {"peak_memory_mib", peak_memory_mib()},
        {"keyframe_window",
         {{"streamed", poses.streamed()},
          {"support", scheme_support(job.scheme, poses.keyframe_count())},
          {"read", report.keys_read},
          {"held_peak", poses.streamed() ? nlohmann::json(report.keys_peak) : nlohmann::json()}}},
        {"seconds",
         {{"read", read_seconds},
          {"bounds", report.bounds_seconds},
          {"blend", report.blend_seconds},
          {"render", report.render_seconds},
          {"encode", report.encode_seconds},
          {"total", total}}}};
    if (video)
        j["video"] = {{"codec", job.video.codec},
                      {"encoder", report.video_encoder},
                      {"crf", crf},
                      {"pix_fmt", job.video.alpha ? "yuva420p" : "yuv420p"},
                      {"frame_rate", rate}};
    if (!report.font.empty()) j["font"] = report.font;
    return j;
}

Command add_render_command(CLI::App& app) {
    auto s = std::make_shared<RenderFlags>();
    CLI::App* cmd = app.add_subcommand(
        "render",
        "Render the frames offscreen through OSMesa to PNG images, a GIF or a video (MP4, MOV, "
        "WebM)");
    cmd->add_option("POSE", s->inputs, "Pose files, directories (natural order) or @list.txt")
        ->required();
    cmd->add_option("-o,--output", s->output, output_examples(OutputCommand::render, " | ", " | "));
    cmd->add_option("--ext", s->ext,
                    "The pose type read from directories (ply, off, obj, stl, om) when one holds "
                    "several");
    cmd->add_option("--contact-sheet", s->contact_sheet,
                    "Also write every keyframe in a labelled grid to this PNG");
    add_scheme_option(*cmd, s->scheme);
    cmd->add_option("--device", s->device, "auto, cpu or cuda (for blending)")
        ->capture_default_str();
    cmd->add_option("--threads", s->threads, "CPU threads for blending (default: every core)");
    cmd->add_flag("--json", s->json, "Print a one-object JSON summary to stdout");
    cmd->add_flag("-q,--quiet", s->quiet, "No messages except errors");
    cmd->add_flag("--skip-existing", s->skip_existing,
                  "One image per frame: keep the frame images already there (complete: writes "
                  "are atomic) and render only the missing ones");
    cmd->add_flag("--no-texture", s->no_texture,
                  "Plain shading: do not draw the texture the poses name");
    cmd->add_flag("--dry-run", s->dry_run,
                  "Print the keyframes with their times, the frames and the output names; write "
                  "nothing (with --json: as JSON)");
    add_timing_options(*cmd, s->timing);

    const char* image = "Image";
    cmd->add_option("--width", s->width, "Image width in pixels")
        ->capture_default_str()
        ->group(image);
    cmd->add_option("--height", s->height, "Image height in pixels")
        ->capture_default_str()
        ->group(image);
    cmd->add_option("--samples", s->samples, "Anti-aliasing: multisamples per pixel (1: none)")
        ->capture_default_str()
        ->group(image);
    cmd->add_option("--background", s->background, "#RRGGBB, or transparent (alpha written)")
        ->capture_default_str()
        ->group(image);
    cmd->add_option("--shading", s->shading, "smooth (vertex normals) or flat (facets)")
        ->capture_default_str()
        ->group(image);
    cmd->add_flag("--wireframe", s->wireframe, "Draw the polygon edges over the surface")
        ->group(image);
    cmd->add_option("--png-compression", s->png_compression,
                    "zlib level 0 (fastest) to 9 (smallest)")
        ->capture_default_str()
        ->group(image);
    cmd->add_option("--png-filter", s->png_filter,
                    "PNG row filter: none, sub, up, avg, paeth, adaptive")
        ->capture_default_str()
        ->group(image);
    cmd->add_option("--encode-threads", s->encode_threads,
                    "PNG encoding threads (default: one per core)")
        ->group(image);

    const char* video = "Video and review";
    cmd->add_option("--video-codec", s->video_codec,
                    "Video codec: h264 (.mp4 .mov, the default) or vp9 (.webm, the default; .mp4)")
        ->group(video);
    cmd->add_option("--crf", s->crf,
                    "Video quality, constant rate factor: lower is better and bigger (h264 0-51, "
                    "default 23; vp9 0-63, default 31)")
        ->group(video);
    cmd->add_option("--label", s->label,
                    "Burn this text into a corner of every frame (PNG, GIF, video); placeholders "
                    "{frame} {frames} {time} {scheme} {pose} {key}")
        ->group(video);
    cmd->add_option("--label-corner", s->label_corner,
                    "bottom-left, bottom-right, top-left or top-right")
        ->capture_default_str()
        ->group(video);
    cmd->add_option("--html", s->html,
                    "Also write a self-contained review page (the video or a flipbook of the "
                    "frames, the contact sheet, the run's summary) to this .html file")
        ->group(video);

    const char* camera = "Camera";
    cmd->add_option("--up", s->up, "Up axis of the poses: y, or z (Blender)")
        ->capture_default_str()
        ->group(camera);
    cmd->add_option("--fov", s->fov, "Vertical field of view, degrees")
        ->capture_default_str()
        ->group(camera);
    cmd->add_option("--azimuth", s->azimuth,
                    "Degrees about the up axis from the front (+Z, or -Y with --up z), "
                    "counter-clockwise seen from above")
        ->capture_default_str()
        ->group(camera);
    cmd->add_option("--elevation", s->elevation, "Degrees above the horizon")
        ->capture_default_str()
        ->group(camera);
    cmd->add_option("--camera-distance", s->camera_distance,
                    "Distance from the framed centre (default: as close as keeps every frame "
                    "inside the image)")
        ->group(camera);

    const char* motion = "Turntable and stills";
    cmd->add_option("--turntable", s->turntable,
                    "N frames with the camera orbiting 360 degrees about the up axis")
        ->group(motion);
    cmd->add_flag("--animate", s->animate,
                  "With --turntable: the animation plays (at --fps, looping) while the camera "
                  "orbits")
        ->group(motion);
    cmd->add_option("--time", s->time,
                    "Render the pose at this time in seconds (a still, or "
                    "the turntable's pose)")
        ->group(motion);
    cmd->add_option("--pose", s->pose,
                    "Render keyframe K (0-based) as it is (a still, or the "
                    "turntable's pose; default for turntables: 0)")
        ->group(motion);

    const char* sheet = "Contact sheet";
    cmd->add_option("--sheet-cell", s->sheet_cell, "Size of one cell, WxH")
        ->capture_default_str()
        ->group(sheet);
    cmd->add_option("--sheet-columns", s->sheet_columns, "Cells per row (default: about square)")
        ->group(sheet);
    return {cmd, [s, cmd] {
                s->given = given_flags(*cmd);
                s->timing.duration_given = s->given.count("--duration") > 0;
                install_stop_handlers();
                try {
                    nlohmann::json j = run_render(*s, nullptr, {&stop_signal()});
                    if (s->json) std::printf("%s\n", j.dump().c_str());
                } catch (const Interrupted& i) {
                    return report_interrupted(i.signal, i.files_kept);
                }
                return 0;
            }};
}

}  // namespace kb

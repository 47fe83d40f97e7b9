// keybake render: inputs -> pose set -> timeline -> backend -> the renderer plugin -> PNG/GIF.
// The renderer (OSMesa + OpenImageIO, hundreds of shared libraries) lives in keybake-render.so
// beside the binary and is loaded only here, so bake and info stay small and fast.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/progress.h"
#include "cli/render_plugin.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "io/frame_pattern.h"
#include "io/inputs.h"
#include "render/render_job.h"

namespace kb {

namespace {

struct RenderSettings {
    std::vector<std::string> inputs;
    std::string output, contact_sheet;
    TimingSettings timing;
    std::string scheme = "bezier2";
    std::string device = "auto";
    int threads = 0;
    bool json = false, quiet = false;

    int width = 1280, height = 720, samples = 4;
    std::string background = "#33373d";
    std::string shading = "smooth";
    bool wireframe = false;
    std::string up = "y";
    double fov = 35, azimuth = 0, elevation = 10, camera_distance = 0;
    int64_t turntable = 0;
    bool animate = false;
    double time = NAN;
    int pose = -1;
    int png_compression = 1;
    std::string png_filter = "none";
    int encode_threads = 0;
    std::string sheet_cell = "240x320";
    int sheet_columns = 0;
};

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

// "#RRGGBB" or "transparent" into the style.
void parse_background(const std::string& text, DrawStyle& style) {
    if (text == "transparent") {
        style.transparent = true;
        return;
    }
    unsigned rgb = 0;
    char tail = 0;
    if (text.size() != 7 || text[0] != '#' ||
        std::sscanf(text.c_str() + 1, "%6x%c", &rgb, &tail) != 1 ||
        text.find_first_not_of("0123456789abcdefABCDEF", 1) != std::string::npos)
        throw InputError("--background " + text + ": expected #RRGGBB or transparent");
    for (int c = 0; c < 3; ++c) style.background[c] = float((rgb >> (16 - 8 * c)) & 255) / 255.0f;
}

int png_filter_flags(const std::string& name) {
    if (name == "none") return 8;
    if (name == "sub") return 16;
    if (name == "up") return 32;
    if (name == "avg") return 64;
    if (name == "paeth") return 128;
    return 0;  // adaptive: libpng picks per row
}

void parse_cell(const std::string& text, ContactSheetSettings& s) {
    char tail = 0;
    if (std::sscanf(text.c_str(), "%dx%d%c", &s.cell_width, &s.cell_height, &tail) != 2 ||
        s.cell_width < 16 || s.cell_height < 16 || s.cell_width > 4096 || s.cell_height > 4096)
        throw InputError("--sheet-cell " + text + ": expected WxH, 16 to 4096 each, e.g. 240x320");
}

RenderJob::Output output_kind(const std::string& output, FramePattern& pattern) {
    if (output.empty()) return RenderJob::Output::none;
    std::string ext = lower_extension(output);
    if (ext == ".gif") return RenderJob::Output::gif;
    if (ext != ".png")
        throw InputError(output +
                         ": unknown image type (use frames/frame_%04d.png, still.png "
                         "or anim.gif)");
    auto parsed = parse_frame_pattern(output);
    if (!parsed) return RenderJob::Output::png_single;
    pattern = *parsed;
    return RenderJob::Output::png_pattern;
}

int run_render(const RenderSettings& s) {
    auto start = std::chrono::steady_clock::now();
    install_stop_handlers();

    // Everything that can be checked before reading the poses is checked first.
    RenderJob job;
    job.scheme = scheme_for(s.scheme);
    DeviceChoice device = choose_device(s.device);
    if (s.output.empty() && s.contact_sheet.empty())
        throw InputError(
            "nothing to render: give -o OUT (frames/frame_%04d.png, still.png, "
            "anim.gif) and/or --contact-sheet sheet.png");
    job.output = output_kind(s.output, job.pattern);
    job.output_path = s.output;
    if (!s.contact_sheet.empty() && lower_extension(s.contact_sheet) != ".png")
        throw InputError("--contact-sheet " + s.contact_sheet + ": the sheet is a .png");
    job.contact_sheet = s.contact_sheet;
    if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
        throw InputError("--width/--height: 1 to 16384 pixels");
    if (s.samples < 1 || s.samples > 64) throw InputError("--samples: 1 to 64");
    if (!(s.fov > 1 && s.fov < 170)) throw InputError("--fov: degrees, between 1 and 170");
    if (s.png_compression < 0 || s.png_compression > 9)
        throw InputError("--png-compression: 0 (fastest) to 9 (smallest)");
    if (s.turntable < 0) throw InputError("--turntable: a frame count >= 1");
    if (s.animate && s.turntable == 0)
        throw InputError(
            "--animate goes with --turntable N (the camera orbits while the "
            "animation plays)");
    const bool fixed_time = !std::isnan(s.time), fixed_pose = s.pose >= 0;
    if (fixed_time && fixed_pose) throw InputError("--time and --pose: give one of them");
    if (s.animate && (fixed_time || fixed_pose))
        throw InputError("--animate plays the animation: it takes no --time or --pose");
    job.still = s.turntable == 0 && (fixed_time || fixed_pose);
    if (job.still && !s.timing.frames.empty())
        throw InputError(
            "--frames selects frames of a sequence or turntable, not of a still "
            "(--time/--pose without --turntable)");
    job.turntable = s.turntable;
    job.animate = s.animate;
    job.pose = s.pose;
    job.time = s.time;
    job.width = s.width;
    job.height = s.height;
    job.samples = s.samples;
    parse_background(s.background, job.style);
    job.style.flat = s.shading == "flat";
    job.style.wireframe = s.wireframe;
    job.view.z_up = s.up == "z";
    job.view.fov_deg = s.fov;
    job.view.azimuth_deg = s.azimuth;
    job.view.elevation_deg = s.elevation;
    job.view.distance = s.camera_distance;
    parse_cell(s.sheet_cell, job.sheet);
    job.sheet.columns = s.sheet_columns;
    job.png = PngSettings{s.png_compression, png_filter_flags(s.png_filter)};
    job.encode_threads = s.encode_threads;
    auto render = reinterpret_cast<RenderEntry>(
        render_plugin_symbol(kRenderEntryName));  // a missing renderer fails fast (exit 3)

    ThreadPool pool(s.threads);
    std::vector<std::string> paths = expand_inputs(s.inputs);
    std::vector<std::string> warnings;
    PoseSet poses = load_poses(paths, pool, warnings);
    Timeline timeline = timeline_for(s.timing, poses.keyframe_count());
    const int64_t count = timeline.frame_count();
    if (fixed_pose && size_t(s.pose) >= poses.keyframe_count())
        throw InputError("--pose " + std::to_string(s.pose) + ": keyframes are numbered 0 to " +
                         std::to_string(poses.keyframe_count() - 1));
    if (fixed_time && !(s.time >= timeline.key_times.front() - 1e-9 &&
                        s.time <= timeline.key_times.back() + 1e-9))
        throw InputError("--time " + std::to_string(s.time) + ": outside the keyframe times " +
                         std::to_string(timeline.key_times.front()) + " to " +
                         std::to_string(timeline.key_times.back()) + " s");
    job.range = job.still         ? FrameRange{0, 1}
                : s.turntable > 0 ? parse_frame_range(s.timing.frames, s.turntable)
                                  : parse_frame_range(s.timing.frames, count);
    if (job.output == RenderJob::Output::png_single && job.range.count() != 1)
        throw InputError(s.output + ": " + std::to_string(job.range.count()) +
                         " frames need a frame number field, e.g. frame_%04d.png (or anim.gif)");
    for (size_t k = 0; k < poses.keyframe_count(); ++k) {
        char t[32];
        std::snprintf(t, sizeof t, " t=%.2f", timeline.key_times[k]);
        job.sheet_labels.push_back(std::filesystem::path(poses.names[k]).stem().string() + t);
    }
    double read_seconds = seconds_since(start);

    std::unique_ptr<Backend> backend = make_backend(device, poses, pool);
    job.poses = &poses;
    job.timeline = &timeline;
    job.backend = backend.get();
    job.cancel = &stop_signal();
    Progress progress(!s.quiet && isatty(2), "rendering");
    job.progress = [&](int64_t done, int64_t total) { progress.update(done, total); };
    RenderReport report;
    render(render_abi(), job, report);
    progress.clear();
    if (report.cancelled) {
        std::fprintf(stderr,
                     "Interrupted (%s): %zu complete output file(s) kept, no partial file\n",
                     report.cancelled == SIGTERM ? "SIGTERM" : "SIGINT", report.outputs.size());
        return 128 + report.cancelled;
    }
    warnings.insert(warnings.end(), report.warnings.begin(), report.warnings.end());
    for (const auto& w : warnings) print_warning(s.quiet, w);
    double total = seconds_since(start);
    const int64_t frames = job.output == RenderJob::Output::none ? 0 : job.range.count();

    if (!s.quiet)
        std::fprintf(stderr,
                     "Rendered %lld frame(s) of %zu vertices at %dx%d (%d samples) with %s in "
                     "%.2f s (render %.2f s, encode %.2f s on workers) -> %s\n",
                     (long long)frames, poses.vertex_count(), s.width, s.height, report.samples,
                     report.gl_renderer.c_str(), total, report.render_seconds,
                     report.encode_seconds,
                     s.output.empty() ? s.contact_sheet.c_str() : s.output.c_str());
    if (s.json) {
        nlohmann::json j = {{"frames", frames},
                            {"first_frame", job.range.first},
                            {"total_frames", s.turntable > 0 ? s.turntable
                                             : job.still     ? 1
                                                             : count},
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
                            {"seconds",
                             {{"read", read_seconds},
                              {"bounds", report.bounds_seconds},
                              {"blend", report.blend_seconds},
                              {"render", report.render_seconds},
                              {"encode", report.encode_seconds},
                              {"total", total}}}};
        std::printf("%s\n", j.dump().c_str());
    }
    return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
    auto s = std::make_shared<RenderSettings>();
    CLI::App* cmd = app.add_subcommand(
        "render", "Render the frames to PNG images (or a GIF) offscreen through OSMesa");
    cmd->add_option("POSE", s->inputs, "Pose files, directories (natural order) or @list.txt")
        ->required();
    cmd->add_option("-o,--output", s->output,
                    "frames/frame_%04d.png | still.png (one frame) | anim.gif");
    cmd->add_option("--contact-sheet", s->contact_sheet,
                    "Also write every keyframe in a labelled grid to this PNG");
    add_scheme_option(*cmd, s->scheme);
    cmd->add_option("--device", s->device, "auto, cpu or cuda (for blending)")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
    cmd->add_option("--threads", s->threads, "CPU threads for blending (default: every core)");
    cmd->add_flag("--json", s->json, "Print a one-object JSON summary to stdout");
    cmd->add_flag("-q,--quiet", s->quiet, "No messages except errors");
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
        ->check(CLI::IsMember({"smooth", "flat"}))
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
        ->check(CLI::IsMember({"none", "sub", "up", "avg", "paeth", "adaptive"}))
        ->group(image);
    cmd->add_option("--encode-threads", s->encode_threads,
                    "PNG encoding threads (default: one per core)")
        ->group(image);

    const char* camera = "Camera";
    cmd->add_option("--up", s->up, "Up axis of the poses: y, or z (Blender)")
        ->capture_default_str()
        ->check(CLI::IsMember({"y", "z"}))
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
    return {cmd, [s] { return run_render(*s); }};
}

}  // namespace kb

#include "cli/render_options.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "io/paths.h"

namespace kb {

namespace {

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

// -o: the render row of the output table, its frame field if any.
void choose_output(const std::string& output, RenderJob& job) {
    job.output_path = output;
    if (output.empty()) return;
    const OutputFormat* format = find_output_format(output, OutputCommand::render);
    if (!format) throw InputError(unknown_output_message(output, OutputCommand::render));
    job.format = format->name;
    job.pattern = output_pattern(*format, output);
}

}  // namespace

RenderJob plan_render(const RenderFlags& s) {
    RenderJob job;
    job.scheme = scheme_for(s.scheme);
    check_one_of("--device", s.device, {"auto", "cpu", "cuda"});
    check_one_of("--shading", s.shading, {"smooth", "flat"});
    check_one_of("--png-filter", s.png_filter, {"none", "sub", "up", "avg", "paeth", "adaptive"});
    check_one_of("--up", s.up, {"y", "z"});
    if (s.output.empty() && s.contact_sheet.empty())
        throw InputError("nothing to render: give -o OUT (" +
                         output_examples(OutputCommand::render) +
                         ") and/or --contact-sheet sheet.png");
    choose_output(s.output, job);
    if (s.skip_existing && !job.pattern)
        throw InputError(
            "--skip-existing is for one image per frame (-o frames/frame_%04d.png), "
            "not " +
            (s.output.empty() ? "a contact sheet alone" : s.output));
    if (!s.contact_sheet.empty() && lower_extension(s.contact_sheet) != ".png")
        throw InputError("--contact-sheet " + s.contact_sheet + ": the sheet is a .png");
    job.contact_sheet = s.contact_sheet;
    if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
        throw InputError("--width/--height: 1 to 16384 pixels");
    if (s.samples < 1 || s.samples > 64) throw InputError("--samples: 1 to 64");
    if (!(s.fov > 1 && s.fov < 170)) throw InputError("--fov: degrees, between 1 and 170");
    if (s.png_compression < 0 || s.png_compression > 9)
        throw InputError("--png-compression: 0 (fastest) to 9 (smallest)");
    auto given = [&](const char* flag) { return s.given.count(flag) > 0; };
    if (given("--threads")) check_range("--threads", s.threads, 1, kMaxThreads);
    if (given("--encode-threads"))
        check_range("--encode-threads", s.encode_threads, 1, kMaxThreads);
    if (given("--sheet-columns")) check_range("--sheet-columns", s.sheet_columns, 1, 1024);
    if (given("--turntable") && s.turntable < 1)
        throw InputError("--turntable " + std::to_string(s.turntable) +
                         ": a frame count, 1 or more (the frames of one orbit)");
    if (given("--pose") && s.pose < 0)
        throw InputError("--pose " + std::to_string(s.pose) +
                         ": a keyframe index, 0 for the first pose");
    if (given("--time")) check_number("--time", s.time, -INFINITY, INFINITY);
    if (given("--camera-distance"))
        check_number("--camera-distance", s.camera_distance, 0, INFINITY, true);
    check_number("--elevation", s.elevation, -90, 90, true);
    check_number("--azimuth", s.azimuth, -INFINITY, INFINITY);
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
    return job;
}

void fit_render_to_poses(RenderJob& job, const RenderFlags& s, const PoseSet& poses,
                         const Timeline& timeline) {
    const bool fixed_time = !std::isnan(s.time), fixed_pose = s.pose >= 0;
    const int64_t count = timeline.frame_count();
    if (fixed_pose && size_t(s.pose) >= poses.keyframe_count())
        throw InputError("--pose " + std::to_string(s.pose) + ": keyframes are numbered 0 to " +
                         std::to_string(poses.keyframe_count() - 1));
    if (fixed_time) check_key_time("--time", s.time, timeline);
    job.range = job.still         ? FrameRange{0, 1}
                : s.turntable > 0 ? frame_range_for(s.timing, s.turntable)
                                  : frame_range_for(s.timing, count);
    if (const OutputFormat* format = find_output_format(job.output_path, OutputCommand::render))
        check_one_frame_per_file(*format, s.output, job.pattern, job.range.count(), "or anim.gif");
    for (size_t k = 0; k < poses.keyframe_count(); ++k) {
        char t[32];
        std::snprintf(t, sizeof t, " t=%.2f", timeline.key_times[k]);
        job.sheet_labels.push_back(std::filesystem::path(poses.names[k]).stem().string() + t);
    }
}

}  // namespace kb

#include "cli/render_options.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/suggest.h"
#include "io/paths.h"
#include "render/label_template.h"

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

std::string joined(const std::vector<std::string>& names, const char* last = " or ") {
    std::string text;
    for (size_t i = 0; i < names.size(); ++i)
        text += (i == 0 ? "" : i + 1 == names.size() ? last : ", ") + names[i];
    return text;
}

// A video -o: the codec for the container, --crf in its range, an even size (YUV 4:2:0
// halves the chroma planes: an odd width or height is refused, not padded, so the video's
// pixels are the PNG render's), alpha only where the codec has it.
void plan_video(const RenderFlags& s, RenderJob& job) {
    auto given = [&](const char* flag) { return s.given.count(flag) > 0; };
    const bool video = is_video_format(job.format);
    if (!video) {
        for (const char* flag : {"--video-codec", "--crf"})
            if (given(flag))
                throw InputError(std::string(flag) +
                                 " is for video outputs (-o turntable.mp4, anim.mov, anim.webm), "
                                 "not " +
                                 (s.output.empty() ? "a contact sheet alone" : s.output));
        return;
    }
#ifndef KEYBAKE_HAS_VIDEO
    throw UnavailableError(s.output +
                           ": this keybake was built without FFmpeg's libraries (Debian: "
                           "libavcodec-dev libavformat-dev libswscale-dev): no video outputs; "
                           "render PNG frames or a GIF");
#endif
    const std::vector<std::string> codecs = video_codecs_for(job.format);
    std::string codec = s.video_codec.empty() ? codecs.front() : s.video_codec;
    if (std::find(codecs.begin(), codecs.end(), codec) == codecs.end()) {
        std::vector<std::string> all;
        for (const VideoCodec& c : kVideoCodecs) all.push_back(c.name);
        std::string hint = find_video_codec(codec) ? "" : did_you_mean(codec, all);
        throw InputError("--video-codec " + codec + hint + ": " + s.output + " (." + job.format +
                         ") takes " + joined(codecs));
    }
    const VideoCodec& info = *find_video_codec(codec);
    if (given("--crf") && (s.crf < info.crf_min || s.crf > info.crf_max))
        throw InputError("--crf " + std::to_string(s.crf) + ": " + codec + " takes " +
                         std::to_string(info.crf_min) + " to " + std::to_string(info.crf_max) +
                         " (" + info.crf_note + "; default " + std::to_string(info.crf_default) +
                         ")");
    if (s.width % 2 || s.height % 2) {
        auto even = [](int v, const char* flag) {
            return v % 2 ? std::string(" ") + flag + " " + std::to_string(v - 1) + " or " +
                               std::to_string(v + 1)
                         : std::string();
        };
        throw InputError("--width " + std::to_string(s.width) + " --height " +
                         std::to_string(s.height) + ": " + s.output +
                         " is YUV 4:2:0 video, which needs an even width and height; use" +
                         even(s.width, "--width") + even(s.height, "--height"));
    }
    job.video.container = job.format;
    job.video.codec = codec;
    job.video.crf = given("--crf") ? s.crf : -1;
    if (job.style.transparent) {
        if (!video_has_alpha(job.format, codec))
            throw InputError("--background transparent: " + codec + " in ." + job.format +
                             " has no alpha channel; alpha needs -o anim.webm (VP9 with alpha) "
                             "or PNG frames (-o frames/frame_%04d.png)");
        job.video.alpha = true;
    }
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
    check_range("--width", s.width, 1, 16384);
    check_range("--height", s.height, 1, 16384);
    check_range("--samples", s.samples, 1, 64);
    check_number("--fov", s.fov, 1, 170, true);
    check_range("--png-compression", s.png_compression, 0, 9);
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
    plan_video(s, job);
    if (!s.label.empty()) {
        std::string out, error;
        if (!expand_label(s.label, nullptr, out, error))
            throw InputError("--label " + s.label + ": " + error +
                             " (placeholders: " + kLabelPlaceholders + ")");
        if (job.format.empty())
            throw InputError(
                "--label is drawn on the frames of -o; the contact sheet has its own "
                "captions");
    }
    job.label = s.label;
    check_one_of("--label-corner", s.label_corner,
                 {"bottom-left", "bottom-right", "top-left", "top-right"});
    job.label_corner = s.label_corner == "top-left"       ? LabelCorner::top_left
                       : s.label_corner == "top-right"    ? LabelCorner::top_right
                       : s.label_corner == "bottom-right" ? LabelCorner::bottom_right
                                                          : LabelCorner::bottom_left;
    if (!s.html.empty()) {
        std::string ext = lower_extension(s.html);
        if (ext != ".html" && ext != ".htm")
            throw InputError("--html " + s.html + ": the review page is a .html file");
        if (job.format.empty())
            throw InputError(
                "--html shows the frames of -o: give -o too (turntable.mp4, "
                "frames/frame_%04d.png, ...)");
    }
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
        check_one_frame_per_file(*format, s.output, job.pattern, job.range.count(),
                                 "or anim.gif, turntable.mp4");
    if (is_video_format(job.format)) {
        job.video.rate = video_rate(timeline.fps);
        if (job.video.rate.num <= 0) {
            char fps[64];
            std::snprintf(fps, sizeof fps, "%.9g", timeline.fps);
            throw InputError(std::string("--fps ") + fps +
                             ": a video's frame rate is a fraction with a denominator up to 1000, "
                             "or an NTSC rate (29.97 = 30000/1001, 23.976, 59.94)");
        }
    }
    for (size_t k = 0; k < poses.keyframe_count(); ++k) {
        char t[32];
        std::snprintf(t, sizeof t, " t=%.2f", timeline.key_times[k]);
        job.sheet_labels.push_back(std::filesystem::path(poses.names[k]).stem().string() + t);
    }
}

}  // namespace kb

#include "render/render_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "core/stopwatch.h"

#include "core/bake.h"
#include "core/error.h"
#include "render/frame_encoders.h"
#include "render/gl_thread.h"
#include "render/image_files.h"
#include "render/label_template.h"
#include "render/label_text.h"
#include "render/render_sink.h"
#ifdef KEYBAKE_HAS_VIDEO
#include "render/video_file.h"
#endif

namespace kb {

namespace {

std::unique_ptr<FrameEncoder> png_encoder(const RenderJob& job) {
    std::function<std::string(int64_t)> name_of;
    if (job.pattern)
        name_of = [pattern = *job.pattern](int64_t f) { return pattern.format(f); };
    else
        name_of = [path = job.output_path](int64_t) { return path; };
    return make_png_encoder(std::move(name_of), job.style.transparent, job.png, job.encode_threads);
}

std::unique_ptr<FrameEncoder> gif_encoder(const RenderJob& job) {
    return make_gif_encoder(job.output_path, job.timeline->fps);
}

std::unique_ptr<FrameEncoder> video_encoder(const RenderJob& job) {
    return make_video_encoder(job.output_path, job.width, job.height, job.video);
}

// The encoder of each render output in io/output_formats.cpp, by the row's name.
struct EncoderRow {
    const char* format;
    std::unique_ptr<FrameEncoder> (*make)(const RenderJob& job);
};
const EncoderRow kEncoders[] = {{"png", png_encoder},
                                {"gif", gif_encoder},
                                {"mp4", video_encoder},
                                {"mov", video_encoder},
                                {"webm", video_encoder}};

std::unique_ptr<FrameEncoder> encoder_for(const RenderJob& job) {
    if (job.format.empty()) return nullptr;
    for (const EncoderRow& row : kEncoders)
        if (job.format == row.format) return row.make(job);
    throw UnavailableError("keybake render: this renderer cannot write " + job.format + " files");
}

}  // namespace

RenderReport run_render_job(const RenderJob& job) {
    const PoseSet& poses = *job.poses;
    const Timeline& timeline = *job.timeline;
    RenderReport report;
    GlThread gl;  // first: a machine that cannot render says so before any work
    report.gl_version = gl.context().version();
    report.gl_renderer = gl.context().renderer();
    report.core_profile = gl.context().core_profile();
    report.samples = job.samples;
    // Labels and contact sheets need a font file: a missing one says so before any work.
    if (!job.label.empty() || !job.contact_sheet.empty()) report.font = find_label_font();
    if (is_video_format(job.format)) {
        const VideoCodec* codec = find_video_codec(job.video.codec);
        report.video_encoder = codec ? codec->encoder : job.video.codec;
#ifdef KEYBAKE_HAS_VIDEO
        report.video_encoder += " (" + video_library_versions() + ")";
#endif
    }

    const bool fixed_pose = job.pose >= 0, fixed_time = !std::isnan(job.time);
    const int64_t count = timeline.frame_count();
    // A sequence is the timeline's frames. A turntable or a still shows a fixed pose
    // (keyframe `pose`, the frame at `time`, or keyframe 0) or, with animate, the animation
    // looping while the camera orbits.
    BakeContext context{poses, timeline, job.scheme, job.range};
    context.skip = job.skip;
    if (job.turntable > 0 || job.still)
        context.frame_at = [&, fixed_pose, fixed_time, count](int64_t f) -> FrameWeights {
            if (fixed_pose)
                return {timeline.key_times[size_t(job.pose)], {{uint32_t(job.pose), 1.0}}};
            if (fixed_time)
                return {job.time, scheme_weights(job.scheme, timeline.key_times, job.time)};
            if (!job.animate) return {timeline.key_times.front(), {{0, 1.0}}};
            double t = timeline.frame_time(f % count);
            return {t, scheme_weights(job.scheme, timeline.key_times, t)};
        };

    RenderMesh mesh = prepare_render_mesh(poses);
    // The base colour texture (checked by the command: a PNG or JPEG within the limits),
    // decoded once and uploaded once; a texture that does not decode is a warning.
    auto decode = [&report](const std::string& path, Image& out) {
        try {
            Image image = read_image(path);
            if (image.channels != 3 && image.channels != 4) {  // grey (+ alpha): to RGBA
                Image rgba(image.width, image.height, 4);
                for (size_t i = 0; i < size_t(image.width) * size_t(image.height); ++i) {
                    const uint8_t* p = image.pixels.data() + i * size_t(image.channels);
                    uint8_t* q = rgba.pixels.data() + 4 * i;
                    q[0] = q[1] = q[2] = p[0];
                    q[3] = image.channels == 2 ? p[1] : 255;
                }
                image = std::move(rgba);
            }
            out = std::move(image);
        } catch (const std::exception& e) {
            report.warnings.push_back(std::string(e.what()) +
                                      ": the texture does not decode; rendered without it");
        }
    };
    if (!mesh.uvs.empty() && poses.has_materials()) {  // each material its own texture
        for (size_t m = 0; m < poses.materials.size(); ++m) {
            const std::string& path = poses.materials[m].texture;
            if (path.empty()) continue;
            size_t same = 0;  // decoded once per distinct file
            while (same < m && poses.materials[same].texture != path) ++same;
            if (same < m)
                mesh.materials[m].texture = mesh.materials[same].texture;
            else
                decode(path, mesh.materials[m].texture);
        }
    } else if (!mesh.uvs.empty() && !poses.texture.empty()) {
        decode(poses.texture, mesh.texture);
    }
    report.triangles = mesh.triangles.size() / 3;
    if (mesh.triangles.empty())
        report.warnings.push_back("the poses have no faces: nothing to draw");

    std::unique_ptr<FrameEncoder> encoder = encoder_for(job);
    try {
        if (encoder) {
            auto start = std::chrono::steady_clock::now();
            // Framed on every frame of the sequence (or orbit), not only on those of
            // --frames: jobs of a farm split then render exactly the frames one run would.
            FrameRange all = job.still           ? job.range
                             : job.turntable > 0 ? FrameRange{0, job.turntable}
                                                 : FrameRange{0, count};
            BakeTimings framing_pass;
            Bounds bounds =
                bounds_over_frames(*job.backend, context, all, job.cancel, &framing_pass);
            Framing framing =
                frame_bounds(bounds, job.view, double(job.width) / job.height, job.turntable > 0);
            report.bounds_seconds = seconds_since(start);
            // Culling the back faces of closed parts is invisible only from outside them. A
            // --camera-distance inside the animation's bounding sphere may put the camera
            // inside the character (and the near plane through it): draw everything
            // two-sided then.
            double radius = 0;
            for (int corner = 0; corner < 8; ++corner) {
                double r2 = 0;
                for (int a = 0; a < 3; ++a) {
                    double v = (corner >> a & 1) ? bounds.max[a] : bounds.min[a];
                    r2 += (v - framing.centre[a]) * (v - framing.centre[a]);
                }
                radius = std::max(radius, std::sqrt(r2));
            }
            if (framing.distance <= radius) mesh.closed_triangles = 0;

            MeshRenderer renderer(gl, mesh, job.width, job.height, job.samples);
            report.samples = renderer.samples();
            RenderSink sink(renderer, framing, job.view, job.style, *encoder, job.turntable);
            std::optional<TextPainter> painter;
            if (!job.label.empty()) {
                painter.emplace(report.font);
                const int64_t frames = job.turntable > 0 ? job.turntable : job.still ? 1 : count;
                sink.set_overlay([&, frames, fixed_pose](const Frame& frame, Image& image) {
                    LabelFields fields;
                    fields.frame = frame.index;
                    fields.frames = frames;
                    fields.time = frame.time;
                    fields.scheme = scheme_name(job.scheme);
                    // The pose: the keyframe weighted most; "key K" at a keyframe's time.
                    uint32_t best = 0;
                    double weight = -INFINITY;
                    for (const KeyWeight& w : frame.weights)
                        if (w.weight > weight) best = w.key, weight = w.weight;
                    fields.pose = std::filesystem::path(poses.names[best]).filename().string();
                    if (fixed_pose) fields.key = job.pose;
                    for (size_t k = 0; k < timeline.key_times.size() && fields.key < 0; ++k)
                        if (std::fabs(frame.time - timeline.key_times[k]) < 1e-6)
                            fields.key = int(k);
                    std::string text, error;
                    expand_label(job.label, &fields, text, error);
                    painter->draw_corner_label(image, text, job.label_corner);
                });
            }
            BakeHooks hooks;
            hooks.cancel = job.cancel;
            hooks.progress = job.progress;
            BakeTimings timings = bake(context, *job.backend, sink, hooks);
            report.keys_read = framing_pass.keys_read + timings.keys_read;
            report.keys_peak = std::max(framing_pass.keys_peak, timings.keys_peak);
            report.blend_seconds = timings.blend;
            report.render_seconds = sink.render_seconds();
            report.encode_seconds = encoder->encode_seconds();
            report.outputs = encoder->outputs();
            for (std::string& w : encoder->warnings()) report.warnings.push_back(std::move(w));
        }
        if (!job.contact_sheet.empty()) {
            auto start = std::chrono::steady_clock::now();
            ContactSheetSettings sheet = job.sheet;
            sheet.samples = job.samples;
            Image image = render_contact_sheet(gl, poses, mesh, job.sheet_labels, job.view,
                                               job.style, sheet, report.font);
            report.render_seconds += seconds_since(start);
            start = std::chrono::steady_clock::now();
            write_png(job.contact_sheet, image, job.style.transparent, job.png);
            report.encode_seconds += seconds_since(start);
            report.outputs.push_back(job.contact_sheet);
        }
    } catch (const Cancelled& c) {
        report.cancelled = c.signal;
        if (encoder) {
            encoder->abandon();  // queued frames are dropped, none is left half-written
            report.outputs = encoder->outputs();
        }
        return report;
    }
    if (report.samples < job.samples)
        report.warnings.push_back("--samples " + std::to_string(job.samples) +
                                  ": this OpenGL offers " + std::to_string(report.samples) +
                                  " samples per pixel, used those");
    return report;
}

}  // namespace kb

#include "render/render_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/bake.h"
#include "core/error.h"
#include "render/frame_writers.h"
#include "render/gl_thread.h"
#include "render/render_sink.h"

namespace kb {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<FrameWriter> writer_for(const RenderJob& job) {
    bool alpha = job.style.transparent;
    switch (job.output) {
        case RenderJob::Output::gif:
            return make_gif_writer(job.output_path, job.timeline->fps);
        case RenderJob::Output::png_single:
            return make_png_writer([path = job.output_path](int64_t) { return path; }, alpha,
                                   job.png, job.encode_threads);
        case RenderJob::Output::png_pattern:
            return make_png_writer([pattern = job.pattern](int64_t f) { return pattern.format(f); },
                                   alpha, job.png, job.encode_threads);
        case RenderJob::Output::none:
            break;
    }
    return nullptr;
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

    const bool fixed_pose = job.pose >= 0, fixed_time = !std::isnan(job.time);
    const int64_t count = timeline.frame_count();
    auto time_of = [&](int64_t f) {
        if (fixed_pose) return timeline.key_times[size_t(job.pose)];
        if (fixed_time) return job.time;
        if (job.turntable > 0 && !job.animate) return timeline.key_times.front();
        return timeline.frame_time(job.turntable > 0 ? f % count : f);
    };
    auto weights_of = [&](int64_t f) {
        if (fixed_pose) return std::vector<KeyWeight>{{uint32_t(job.pose), 1.0}};
        if ((job.turntable > 0 || job.still) && !job.animate && !fixed_time)
            return std::vector<KeyWeight>{{0, 1.0}};
        return scheme_weights(job.scheme, timeline.key_times, time_of(f));
    };

    RenderMesh mesh = prepare_render_mesh(poses);
    report.triangles = mesh.triangles.size() / 3;
    if (mesh.triangles.empty())
        report.warnings.push_back("the poses have no faces: nothing to draw");

    std::unique_ptr<FrameWriter> writer = writer_for(job);
    try {
        if (writer) {
            auto start = std::chrono::steady_clock::now();
            // Framed on every frame of the sequence (or orbit), not only on those of
            // --frames: jobs of a farm split then render exactly the frames one run would.
            FrameRange all = job.still           ? job.range
                             : job.turntable > 0 ? FrameRange{0, job.turntable}
                                                 : FrameRange{0, count};
            Bounds bounds = bounds_over_frames(*job.backend, poses, all, weights_of, job.cancel);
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
            RenderSink sink(renderer, framing, job.view, job.style, *writer, job.turntable);
            BakeHooks hooks;
            hooks.cancel = job.cancel;
            hooks.progress = job.progress;
            BakeTimings timings =
                job.turntable > 0 || job.still
                    ? drive_frames(poses, *job.backend, sink, job.range, weights_of, time_of, hooks)
                    : bake(BakeContext{poses, timeline, job.scheme, job.range}, *job.backend, sink,
                           hooks);
            report.blend_seconds = timings.blend;
            report.render_seconds = sink.render_seconds();
            report.encode_seconds = writer->encode_seconds();
            report.outputs = writer->outputs();
        }
        if (!job.contact_sheet.empty()) {
            auto start = std::chrono::steady_clock::now();
            ContactSheetSettings sheet = job.sheet;
            sheet.samples = job.samples;
            Image image =
                render_contact_sheet(gl, poses, mesh, job.sheet_labels, job.view, job.style, sheet);
            report.render_seconds += seconds_since(start);
            start = std::chrono::steady_clock::now();
            write_png(job.contact_sheet, image, job.style.transparent, job.png);
            report.encode_seconds += seconds_since(start);
            report.outputs.push_back(job.contact_sheet);
        }
    } catch (const Cancelled& c) {
        report.cancelled = c.signal;
        if (writer) {
            writer->abandon();  // queued frames are dropped, none is left half-written
            report.outputs = writer->outputs();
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

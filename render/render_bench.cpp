#include "render/render_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "core/bake.h"
#include "core/normals.h"
#include "core/stopwatch.h"
#include "core/timeline.h"
#include "render/gl_context.h"
#include "render/gl_scene.h"
#include "render/gl_thread.h"
#include "render/render_sink.h"

namespace kb {

RenderBenchResult run_render_bench(const RenderBenchJob& job) {
    const PoseSet& poses = *job.poses;
    RenderBenchResult result;
    RenderMesh mesh = prepare_render_mesh(poses);
    result.triangles = mesh.triangles.size() / 3;
    if (job.texture && !mesh.uvs.empty()) mesh.texture = *job.texture;

    // The animation stretched over job.frames frames at 30 fps, framed once on all of them.
    Timeline timeline =
        make_timeline(poses.keyframe_count(), std::max(job.frames - 1, 1) / 30.0, {}, 30);
    FrameRange range{0, std::min<int64_t>(job.frames, timeline.frame_count())};
    ViewSettings view;
    DrawStyle style;
    BakeContext bake_context{poses, timeline, Scheme::bezier2, range};
    Bounds bounds = bounds_over_frames(*job.backend, bake_context, range);
    Framing framing = frame_bounds(bounds, view, double(job.width) / job.height, false);
    Camera camera = camera_for(framing, view, 0);

    // 1. The bare loop: keyframe positions with precomputed normals (a different mesh every
    //    frame, so every frame uploads), draw (closed parts culled, as the pipeline does),
    //    read back. Nothing else.
    Image image;
    {
        GlContext context;
        result.gl_renderer = context.renderer();
        GlScene scene(context, mesh.vertex_count, mesh.triangles, mesh.edges, job.width, job.height,
                      job.samples, mesh.closed_triangles);
        if (!mesh.texture.pixels.empty()) scene.set_texture(mesh.uvs.data(), mesh.texture);
        result.samples = scene.samples();
        std::vector<std::vector<float>> normals;
        for (const auto& p : poses.positions)
            normals.push_back(vertex_normals(p.data(), mesh.vertex_count, mesh.triangles));
        auto draw = [&](int64_t f) {
            size_t k = size_t(f) % poses.keyframe_count();
            scene.draw(poses.positions[k].data(), normals[k].data(), poses.key_colors(k), camera,
                       style);
            scene.read(image, false);
        };
        for (int64_t f = 0; f < 3; ++f) draw(f);  // warm up: shaders compiled, buffers made
        auto t = std::chrono::steady_clock::now();
        for (int64_t f = 0; f < range.count(); ++f) draw(f);
        result.bare_fps = double(range.count()) / seconds_since(t);
    }

    // 2. PNG encoding of that frame alone, at the job's setting and at OIIO's default.
    result.pixel_bytes = image.pixels.size() / 4 * 3;  // RGB
    result.png_seconds = best_seconds(
        5, [&] { result.png_bytes = encode_png(image, false, job.png, "bench").size(); });
    result.png_default_seconds = best_seconds(2, [&] {
        result.png_default_bytes = encode_png(image, false, PngSettings{6, 0}, "bench").size();
    });

    // 3. The pipeline, as `keybake render` runs it.
    std::filesystem::remove_all(job.dir);
    {
        GlThread gl;
        MeshRenderer renderer(gl, mesh, job.width, job.height, job.samples);
        std::string dir = job.dir;
        auto encoder = make_png_encoder(
            [dir](int64_t f) {
                char name[32];
                std::snprintf(name, sizeof name, "/frame_%04lld.png", (long long)f);
                return dir + name;
            },
            false, job.png, 0);
        RenderSink sink(renderer, framing, view, style, *encoder);
        auto t = std::chrono::steady_clock::now();
        bake(bake_context, *job.backend, sink);
        result.pipeline_fps = double(range.count()) / seconds_since(t);
        result.render_seconds = sink.render_seconds();
        result.encode_seconds = encoder->encode_seconds();
    }
    // 4. The same pipeline into one MP4 (H.264, the defaults of -o turntable.mp4).
    if (job.video) {
        std::filesystem::remove_all(job.dir);
        try {
            GlThread gl;
            MeshRenderer renderer(gl, mesh, job.width, job.height, job.samples);
            VideoSettings video;
            video.container = "mp4";
            video.codec = "h264";
            video.rate = VideoRate{30, 1};
            const std::string path = job.dir + "/bench.mp4";
            auto encoder = make_video_encoder(path, job.width, job.height, video);
            RenderSink sink(renderer, framing, view, style, *encoder);
            auto t = std::chrono::steady_clock::now();
            bake(bake_context, *job.backend, sink);
            result.video_fps = double(range.count()) / seconds_since(t);
            result.video_encode_seconds = encoder->encode_seconds();
            result.video_bytes = std::filesystem::file_size(path);
        } catch (const std::exception& e) {
            result.video_note = e.what();
        }
    }
    std::filesystem::remove_all(job.dir);
    return result;
}

}  // namespace kb

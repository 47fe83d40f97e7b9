// keybake-render-bench: frames/s of the full render pipeline (blend, normals, draw, read
// back, PNG encoding on workers, atomic writes) next to a bare OSMesa draw-and-read loop of
// the same mesh at the same size, in one run (SPEC §10: within 2x). Also times PNG encoding
// of one frame at a few settings.
//
//   keybake-render-bench [--vertices 20000] [--frames 120] [--width 1280] [--height 720]
//                        [--samples 4] [--png-compression 1] [--out DIR]
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/bake.h"
#include "core/normals.h"
#include "core/thread_pool.h"
#include "render/gl_context.h"
#include "render/gl_scene.h"
#include "render/gl_thread.h"
#include "render/render_sink.h"
#include "tests/support/figure.h"

namespace {

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
    size_t vertices = 20000;
    int frames = 120, width = 1280, height = 720, samples = 4, level = 1;
    std::string out = (std::filesystem::temp_directory_path() / "keybake-render-bench").string();
    for (int i = 1; i + 1 < argc; i += 2) {
        std::string a = argv[i];
        if (a == "--vertices")
            vertices = std::strtoul(argv[i + 1], nullptr, 10);
        else if (a == "--frames")
            frames = std::atoi(argv[i + 1]);
        else if (a == "--width")
            width = std::atoi(argv[i + 1]);
        else if (a == "--height")
            height = std::atoi(argv[i + 1]);
        else if (a == "--samples")
            samples = std::atoi(argv[i + 1]);
        else if (a == "--png-compression")
            level = std::atoi(argv[i + 1]);
        else if (a == "--out")
            out = argv[i + 1];
        else {
            std::fprintf(stderr, "unknown option %s\n", a.c_str());
            return 2;
        }
    }
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
    mallopt(M_MMAP_THRESHOLD, 256 << 20);

    kb::test::FigureOptions fo;
    fo.target_vertices = vertices;
    std::vector<kb::Mesh> meshes = kb::test::make_figure_poses(fo);
    kb::PoseSet poses;
    for (size_t k = 0; k < meshes.size(); ++k)
        kb::add_pose(poses, std::move(meshes[k]), "pose_" + std::to_string(k));
    kb::RenderMesh mesh = kb::prepare_render_mesh(poses);
    std::printf("mesh: %zu vertices, %zu triangles, %zu keyframes; %dx%d, %d samples\n",
                mesh.vertex_count, mesh.triangles.size() / 3, poses.keyframe_count(), width, height,
                samples);

    // The animation stretched over `frames` frames at 30 fps.
    kb::Timeline timeline =
        kb::make_timeline(poses.keyframe_count(), std::max(frames - 1, 1) / 30.0, {}, 30);
    kb::FrameRange range{0, std::min<int64_t>(frames, timeline.frame_count())};
    kb::ViewSettings view;
    kb::DrawStyle style;
    kb::ThreadPool pool(0);
    auto backend = kb::make_cpu_backend(poses, pool);
    auto weights_of = [&](int64_t f) {
        return kb::scheme_weights(kb::Scheme::bezier2, timeline.key_times, timeline.frame_time(f));
    };
    kb::Bounds bounds = kb::bounds_over_frames(*backend, poses, range, weights_of);
    kb::Framing framing = kb::frame_bounds(bounds, view, double(width) / height, false);
    kb::Camera camera = kb::camera_for(framing, view, 0);

    // 1. The bare loop: keyframe positions and precomputed normals, draw, read back.
    double bare_fps = 0;
    {
        kb::GlContext context;
        std::printf("GL: %s, %s\n", context.version().c_str(), context.renderer().c_str());
        kb::GlScene scene(context, mesh.vertex_count, mesh.triangles, mesh.edges, width, height,
                          samples);
        std::vector<std::vector<float>> normals;
        for (const auto& p : poses.positions)
            normals.push_back(kb::vertex_normals(p.data(), mesh.vertex_count, mesh.triangles));
        kb::Image image;
        for (int warm = 0; warm < 3; ++warm) {
            scene.draw(poses.positions[0].data(), normals[0].data(), poses.colors[0].data(), camera,
                       style);
            scene.read(image, false);
        }
        auto t = std::chrono::steady_clock::now();
        for (int64_t f = 0; f < range.count(); ++f) {
            size_t k = size_t(f) % poses.keyframe_count();  // a different mesh every frame
            const float* colors =
                poses.blends_colors() ? poses.colors[k].data() : poses.colors[0].data();
            scene.draw(poses.positions[k].data(), normals[k].data(), colors, camera, style);
            scene.read(image, false);
        }
        double s = since(t);
        bare_fps = double(range.count()) / s;
        std::printf("bare draw+read loop:   %lld frames in %.2f s = %.1f frames/s\n",
                    (long long)range.count(), s, bare_fps);

        // PNG encoding of the last frame, for choosing the default.
        for (auto [lvl, filter, name] :
             {std::tuple{6, 0, "level 6, adaptive (OIIO default)"},
              std::tuple{1, 0, "level 1, adaptive"}, std::tuple{1, 8, "level 1, none"},
              std::tuple{1, 32, "level 1, up"}}) {
            auto te = std::chrono::steady_clock::now();
            auto bytes = kb::encode_png(image, false, kb::PngSettings{lvl, filter}, "bench");
            std::printf("  PNG %-36s %6.1f ms  %8zu bytes\n", name, 1e3 * since(te), bytes.size());
        }
    }

    // 2. The pipeline, as keybake render runs it.
    std::filesystem::remove_all(out);
    double pipe_fps = 0;
    {
        kb::GlThread gl;
        kb::MeshRenderer renderer(gl, mesh, width, height, samples);
        std::string dir = out;
        auto writer = kb::make_png_writer(
            [dir](int64_t f) {
                char name[64];
                std::snprintf(name, sizeof name, "/frame_%04lld.png", (long long)f);
                return dir + name;
            },
            false, kb::PngSettings{level, 8}, 0);
        kb::RenderSink sink(renderer, framing, view, style, *writer);
        auto t = std::chrono::steady_clock::now();
        kb::BakeTimings timings =
            kb::bake(kb::BakeContext{poses, timeline, kb::Scheme::bezier2, range}, *backend, sink);
        double s = since(t);
        pipe_fps = double(range.count()) / s;
        std::printf(
            "render pipeline:       %lld frames in %.2f s = %.1f frames/s "
            "(render %.2f s, encode %.2f s on workers, blend %.2f s)\n",
            (long long)range.count(), s, pipe_fps, sink.render_seconds(), writer->encode_seconds(),
            timings.blend);
    }
    std::printf("ratio bare / pipeline: %.2f (target <= 2)\n", bare_fps / pipe_fps);
    std::filesystem::remove_all(out);
    return 0;
}

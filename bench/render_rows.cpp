#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "bench/bench.h"
#include "bench/timing.h"

#ifdef KEYBAKE_HAS_RENDER
#include "core/backend.h"
#include "core/thread_pool.h"
#include "render/plugin_loader.h"
#include "render/render_bench.h"
#include "samples/figure/figure.h"
#endif

namespace kb {

void bench_render(ThreadPool& pool, const BenchOptions& options, std::vector<BenchRow>& rows) {
    BenchRow none;
    none.name = "render 1280x720";
#ifndef KEYBAKE_HAS_RENDER
    (void)pool;
    (void)options;
    none.note = "skipped: this keybake was built without the renderer";
    rows.push_back(none);
#else
    RenderBenchEntry run = nullptr;
    try {
        run = reinterpret_cast<RenderBenchEntry>(render_plugin_symbol(kRenderBenchEntryName));
    } catch (const std::exception& e) {
        none.note = std::string("skipped: ") + e.what();
        rows.push_back(none);
        return;
    }
    struct Size {
        size_t vertices;
        int frames;
        const char* name;
        bool textured;
    };
    const Size sizes[] = {{20000, options.quick ? 20 : 60, "40k", false},
                          {20000, options.quick ? 20 : 60, "40k", true},
                          {200000, options.quick ? 8 : 20, "400k", false}};
    // The figure's generated 1024 x 1024 texture, for the textured row.
    Image texture(1024, 1024, 3);
    texture.pixels = make_figure_texture(1024);
    for (const Size& size : sizes) {
        FigureOptions fo;
        fo.target_vertices = size.vertices;
        fo.uvs = size.textured;
        std::vector<Mesh> meshes = make_figure_poses(fo);
        PoseSet poses;
        for (size_t k = 0; k < meshes.size(); ++k) {
            add_pose(poses, std::move(meshes[k]), bench::key_name(int(k)));
        }
        auto backend = make_cpu_backend(poses, pool);
        RenderBenchJob job;
        job.poses = &poses;
        job.backend = backend.get();
        job.frames = size.frames;
        job.dir = options.dir + "/render";
        if (size.textured) job.texture = &texture;
        job.video = size.vertices == 20000 && !size.textured;
        RenderBenchResult r;
        try {
            run(render_bench_abi(), job, r);
        } catch (const std::exception& e) {
            none.note = std::string("failed: ") + e.what();
            rows.push_back(none);
            return;
        }
        BenchRow row;
        row.name = std::string("render ") + size.name + " triangles 1280x720 + PNG" +
                   (size.textured ? ", textured" : "");
        row.value = r.pipeline_fps;
        row.unit = "frames/s";
        row.limit = r.bare_fps;
        row.limit_name = "bare OSMesa loop";
        row.target = 0.5;  // within 2x of the bare loop
        char note[160];
        std::snprintf(note, sizeof note, "%zu triangles, %d samples, %d frames%s", r.triangles,
                      r.samples, job.frames,
                      size.vertices == 20000 ? (size.textured ? "; 1024^2 sRGB texture, mipmapped; "
                                                                "target >= 30 frames/s here"
                                                              : "; target >= 30 frames/s here")
                                             : "");
        row.note = note;
        rows.push_back(row);

        if (job.video) {
            BenchRow video;
            video.name = "render 40k triangles 1280x720 + MP4 (H.264)";
            if (r.video_fps > 0) {
                video.value = r.video_fps;
                video.unit = "frames/s";
                video.limit = r.pipeline_fps;
                video.limit_name = "the same render to PNG";
                video.target = 0;
                std::snprintf(note, sizeof note,
                              "x264 crf 23 preset faster, yuv420p; %.2fx the PNG pipeline; "
                              "encode %.1f ms/frame on its thread; %zu kB; target >= 30 "
                              "frames/s here",
                              r.video_fps / r.pipeline_fps,
                              1e3 * r.video_encode_seconds / job.frames, r.video_bytes / 1000);
                video.note = note;
            } else {
                video.note = "skipped: " + r.video_note;
            }
            rows.push_back(video);
        }
        if (size.vertices == 20000 && !size.textured) {
            BenchRow png;
            png.name = "PNG encode 1280x720 RGB";
            png.value = double(r.pixel_bytes) / r.png_seconds * 1e-6;
            png.unit = "MB/s";
            std::snprintf(note, sizeof note,
                          "level %d: %.1f ms, %zu kB; OIIO default: %.1f ms, %zu kB",
                          job.png.compression, r.png_seconds * 1e3, r.png_bytes / 1000,
                          r.png_default_seconds * 1e3, r.png_default_bytes / 1000);
            png.note = note;
            rows.push_back(png);
        }
    }
#endif
}

}  // namespace kb

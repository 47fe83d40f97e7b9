#pragma once
// The renderer's rows of `keybake bench` (targets: docs/performance.md#targets): frames/s of
// the whole render pipeline as `keybake render` runs it (blend, normals, draw, read back, PNG
// encoded on workers, atomic files) next to a bare OSMesa draw-and-read loop of the same
// triangles at the same size, measured back to back in one process, and PNG encoding alone.
// Runs in the plugin.
#include <string>

#include "core/backend.h"
#include "core/pose_set.h"
#include "render/image.h"
#include "render/image_files.h"

namespace kb {

struct RenderBenchJob {
    const PoseSet* poses = nullptr;
    Backend* backend = nullptr;  // blends the pipeline's frames
    int frames = 60;             // per loop
    int width = 1280, height = 720, samples = 4;
    PngSettings png;  // the pipeline's and the encode row's settings
    // Set (with UVs in the poses): both loops draw it, as a textured `keybake render` does.
    const Image* texture = nullptr;
    std::string dir;  // the pipeline's PNG files go here (removed after)
    // Also the same pipeline into one H.264 MP4 (the default -o turntable.mp4 settings).
    bool video = false;
};

struct RenderBenchResult {
    std::string gl_renderer;
    size_t triangles = 0;
    int samples = 1;  // as the framebuffer was made
    double bare_fps = 0, pipeline_fps = 0;
    double render_seconds = 0, encode_seconds = 0;  // the pipeline's, encode summed on workers
    int encode_threads = 0;
    // One frame encoded alone, best of a few, at job.png: seconds, PNG bytes, pixel bytes.
    double png_seconds = 0;
    size_t png_bytes = 0, pixel_bytes = 0;
    // The same frame at OpenImageIO's defaults (zlib level 6, adaptive filters), for the size
    // and time the default setting saves.
    double png_default_seconds = 0;
    size_t png_default_bytes = 0;
    // job.video: frames/s of the pipeline into an MP4 (0 with video_note saying why not),
    // seconds of encoding on the encoder's thread, the file's bytes.
    double video_fps = 0, video_encode_seconds = 0;
    size_t video_bytes = 0;
    std::string video_note;
};

// Throws UnavailableError (no usable OpenGL), OutputError.
RenderBenchResult run_render_bench(const RenderBenchJob& job);

constexpr unsigned render_bench_abi() {
    return 2u ^ unsigned(sizeof(RenderBenchJob) << 8) ^ unsigned(sizeof(RenderBenchResult) << 20);
}
using RenderBenchEntry = void (*)(unsigned abi, const RenderBenchJob& job,
                                  RenderBenchResult& result);
inline constexpr const char* kRenderBenchEntryName = "keybake_render_bench";

}  // namespace kb

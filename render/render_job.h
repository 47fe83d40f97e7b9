#pragma once
// One `keybake render` run, from loaded poses to image files: the renderer's whole job,
// behind one function so it can live in a plugin (keybake-render.so) that the keybake
// binary loads only when it renders. OSMesa (LLVM) and OpenImageIO (with its codecs) map
// hundreds of libraries: linked into keybake, every `bake` and `info` would start 100x
// slower and 35x bigger.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/backend.h"
#include "core/pose_set.h"
#include "core/schemes.h"
#include "core/timeline.h"
#include "io/frame_pattern.h"
#include "render/camera.h"
#include "render/contact_sheet.h"
#include "render/gl_scene.h"
#include "render/image_files.h"
#include "render/label_text.h"
#include "render/video_settings.h"

namespace kb {

struct RenderJob {
    const PoseSet* poses = nullptr;
    const Timeline* timeline = nullptr;
    Scheme scheme = Scheme::bezier2;
    Backend* backend = nullptr;  // blends the frames (CPU or CUDA, chosen by the caller)

    // What is rendered. A sequence: timeline frames [range). A turntable (turntable > 0):
    // frames [range) of an orbit of `turntable` frames, on a fixed pose or, with animate,
    // while the animation plays (frame f at animation frame f mod frame_count). A still:
    // one frame (range {0, 1}) of a fixed pose. The fixed pose is keyframe `pose` as it is,
    // or the scheme's frame at `time`, or keyframe 0. The camera is framed on all frames of
    // the sequence or orbit, whatever the range, so split runs match one whole run.
    FrameRange range;
    int64_t turntable = 0;
    bool animate = false;
    bool still = false;
    int pose = -1;
    double time = NAN;

    int width = 1280, height = 720, samples = 4;
    DrawStyle style;
    ViewSettings view;

    // The -o output: `format` is its row name in io/output_formats.cpp ("png", "gif"), empty
    // for none (a contact sheet only); `pattern` is set for one file per frame.
    std::string format;
    std::optional<FramePattern> pattern;
    std::string output_path;
    PngSettings png;
    int encode_threads = 0;  // <= 0: one per hardware thread
    VideoSettings video;     // for the video rows (mp4, mov, webm)

    // --label: burned into every frame (render/label_template.h's placeholders); empty: none.
    std::string label;
    LabelCorner label_corner = LabelCorner::bottom_left;

    std::string contact_sheet;  // empty: none
    ContactSheetSettings sheet;
    std::vector<std::string> sheet_labels;  // one per keyframe

    const std::atomic<int>* cancel = nullptr;  // non-zero: stop between frames
    std::function<void(int64_t done, int64_t total)> progress;
    // Set: frames for which it is true are neither rendered nor written (--skip-existing).
    std::function<bool(int64_t)> skip;
};

struct RenderReport {
    std::vector<std::string> outputs;  // complete files, frames in order, then the sheet
    std::vector<std::string> warnings;
    std::string gl_version, gl_renderer;
    bool core_profile = false;
    int samples = 1;            // multisamples per pixel actually used
    std::string video_encoder;  // "libx264 (libavcodec 59.37.100, ...)" for video outputs
    std::string font;           // the font file labels were drawn with, if any
    size_t triangles = 0;
    int cancelled = 0;  // the signal that stopped the run, or 0
    double bounds_seconds = 0, blend_seconds = 0, render_seconds = 0, encode_seconds = 0;
    // A streamed set's keyframe window: keyframes read (the framing pass's and the render's),
    // the most the render held at once.
    size_t keys_read = 0, keys_peak = 0;
};

// Runs the job. Throws InputError, UnavailableError (no usable OpenGL context), OutputError.
// An interrupted run returns with `cancelled` set; files not complete are not left behind.
RenderReport run_render_job(const RenderJob& job);

// The plugin's entry point, looked up by name. `abi` must equal render_abi() as the plugin
// was built, so a plugin from another build is refused (UnavailableError) instead of misread.
constexpr unsigned render_abi() {
    return 1u ^ unsigned(sizeof(RenderJob) << 8) ^ unsigned(sizeof(RenderReport) << 20);
}
using RenderEntry = void (*)(unsigned abi, const RenderJob& job, RenderReport& report);
inline constexpr const char* kRenderEntryName = "keybake_render_run";

}  // namespace kb

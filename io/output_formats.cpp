#include "io/output_formats.h"

#include "core/error.h"
#include "core/suggest.h"
#include "io/mesh_writers.h"
#include "io/paths.h"

namespace kb {

namespace {

std::unique_ptr<FrameSink> make_glb(const SinkOptions& o) {
    GltfOptions gltf = o.gltf;
    gltf.binary = true;
    return make_gltf_writer(o.path, gltf, o.notes, o.pool);
}

std::unique_ptr<FrameSink> make_gltf(const SinkOptions& o) {
    GltfOptions gltf = o.gltf;
    gltf.binary = false;
    return make_gltf_writer(o.path, gltf, o.notes, o.pool);
}

// One file per frame (a pattern), or one frame to one file (o.path, no field).
std::unique_ptr<FrameSink> make_mesh_frames(const SinkOptions& o, MeshFormat format) {
    return make_frame_mesh_writer(o.pattern, o.path, format, o.ascii);
}

std::unique_ptr<FrameSink> make_ply(const SinkOptions& o) {
    return make_mesh_frames(o, MeshFormat::ply);
}
std::unique_ptr<FrameSink> make_off(const SinkOptions& o) {
    return make_mesh_frames(o, MeshFormat::off);
}
std::unique_ptr<FrameSink> make_obj(const SinkOptions& o) {
    return make_mesh_frames(o, MeshFormat::obj);
}

std::unique_ptr<FrameSink> make_pc2(const SinkOptions& o) {
    return make_pc2_writer(o.path);
}

using C = OutputCommand;
using F = OutputFiles;

// name, extension, example, description, command, files, blended, writer
const OutputFormat kFormats[] = {
    {"glb", ".glb", "anim.glb",
     "glTF 2.0 binary: keyframes as morph targets, the weights as an animation", C::bake, F::one,
     false, make_glb},
    {"gltf", ".gltf", "anim.gltf",
     "glTF 2.0 JSON plus a .bin buffer beside it (same content as .glb)", C::bake, F::one, false,
     make_gltf, gltf_buffer_path},
    {"ply", ".ply", "frames/frame_%04d.ply",
     "one PLY mesh per frame (binary little-endian, or --ascii); still.ply for one frame", C::bake,
     F::either, true, make_ply},
    {"off", ".off", "frames/frame_%04d.off", "one OFF mesh per frame (COFF with colours)", C::bake,
     F::either, true, make_off},
    {"obj", ".obj", "frames/frame_%04d.obj", "one Wavefront OBJ mesh per frame", C::bake, F::either,
     true, make_obj},
    {"pc2", ".pc2", "anim.pc2",
     "PC2 point cache (Blender's Mesh Cache modifier) plus the rest mesh as .ply", C::bake, F::one,
     true, make_pc2, pc2_rest_mesh_path},
    {"png", ".png", "frames/frame_%04d.png",
     "PNG images, one per frame (or still.png for one frame)", C::render, F::either, true, nullptr},
    {"gif", ".gif", "anim.gif", "one looping animated GIF", C::render, F::one, true, nullptr},
    {"mp4", ".mp4", "turntable.mp4",
     "MP4 video: H.264 (or --video-codec vp9), yuv420p BT.709, index first (+faststart)", C::render,
     F::one, true, nullptr},
    {"mov", ".mov", "anim.mov", "QuickTime video: H.264, yuv420p BT.709, index first", C::render,
     F::one, true, nullptr},
    {"webm", ".webm", "anim.webm",
     "WebM video: VP9, yuv420p BT.709 (with alpha for --background transparent)", C::render, F::one,
     true, nullptr},
};

}  // namespace

std::span<const OutputFormat> output_formats() {
    return kFormats;
}

const OutputFormat* find_output_format(const std::string& path, OutputCommand command) {
    const std::string ext = lower_extension(path);
    for (const OutputFormat& f : kFormats)
        if (f.command == command && ext == f.extension) return &f;
    return nullptr;
}

std::string output_examples(OutputCommand command, const char* separator, const char* last) {
    std::vector<std::string> names;
    bool still = false;  // one "still.<ext>" example, after the first type that takes one
    for (const OutputFormat& f : kFormats)
        if (f.command == command) {
            names.push_back(f.example);
            if (f.files == F::either && !still) names.push_back(std::string("still") + f.extension);
            still = still || f.files == F::either;
        }
    std::string text;
    for (size_t i = 0; i < names.size(); ++i)
        text += (i == 0 ? "" : i + 1 == names.size() ? last : separator) + names[i];
    return text;
}

std::string unknown_output_message(const std::string& path, OutputCommand command) {
    std::vector<std::string> extensions;
    for (const OutputFormat& f : kFormats)
        if (f.command == command) extensions.push_back(f.extension);
    std::string ext = lower_extension(path);
    std::string hint = ext.empty() ? "" : did_you_mean(ext, extensions);
    return path + ": unknown " + (command == C::bake ? "output" : "render output") + " type" +
           hint + " (use " + output_examples(command) + ")";
}

std::optional<FramePattern> output_pattern(const OutputFormat& format, const std::string& path) {
    if (format.files == F::one) return std::nullopt;
    return parse_frame_pattern(path);
}

std::vector<std::string> output_names(const OutputFormat& format, const std::string& path,
                                      const std::optional<FramePattern>& pattern,
                                      FrameRange range) {
    std::vector<std::string> names;
    if (pattern)
        for (int64_t f = range.first; f < range.last; ++f) names.push_back(pattern->format(f));
    else
        names.push_back(path);
    if (format.companion) names.push_back(format.companion(path));
    return names;
}

std::unique_ptr<FrameSink> make_output_sink(SinkOptions options) {
    const OutputFormat* format = find_output_format(options.path, C::bake);
    if (!format) throw InputError(unknown_output_message(options.path, C::bake));
    options.pattern = output_pattern(*format, options.path);
    return format->make_sink(options);
}

}  // namespace kb

#pragma once
// Every output type keybake writes, in one table (io/output_formats.cpp). `bake` and
// `render` pick the type from it by extension; their -o help, their errors, --version,
// docs/usage.md and the tests list the types from it. Adding a bake output is one new writer
// file plus one row; a render output adds its encoder to render/render_job.cpp's table too
// (the renderer is a plugin that io/ cannot call).
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/frame_sink.h"
#include "io/frame_pattern.h"
#include "io/gltf_writer.h"

namespace kb {

enum class OutputCommand { bake, render };

// How an output spreads over files: one file for the whole run, or either (one file per
// frame when the name has a frame field, frame_%04d; one frame to one file when it has none).
enum class OutputFiles { one, either };

// What a bake writer may take from the command line.
struct SinkOptions {
    std::string path;                     // as given to -o
    std::optional<FramePattern> pattern;  // parsed from `path` when it has a frame field
    bool ascii = false;                   // PLY: ASCII instead of binary little-endian
    GltfOptions gltf;
    std::vector<std::string>* notes = nullptr;  // non-fatal problems, one line each
    ThreadPool* pool = nullptr;                 // glTF: reads the keyframes on it (or null)
};

struct OutputFormat {
    const char* name;         // "glb": --version and --json list these
    const char* extension;    // ".glb", lower case
    const char* example;      // "anim.glb", "frames/frame_%04d.ply": the -o help
    const char* description;  // one line, for docs and --help
    OutputCommand command;
    OutputFiles files;
    // Writes blended frames, so a bake reads the keyframes through the window
    // (core/key_window.h); false: writes the keyframes themselves (glTF's morph targets).
    bool blended;
    // The writer, for bake outputs; null for render outputs (the renderer makes those).
    // Throws InputError when the options do not fit the type (no frame field, ...).
    std::unique_ptr<FrameSink> (*make_sink)(const SinkOptions& options);
    // The file written beside `path` (.gltf: its .bin; .pc2: the rest mesh), or null.
    std::string (*companion)(const std::string& path) = nullptr;
};

// The whole table, in the order help and --version list it.
std::span<const OutputFormat> output_formats();

// The row for `path`'s extension (any case) among `command`'s outputs, or null.
const OutputFormat* find_output_format(const std::string& path, OutputCommand command);

// `command`'s example names: "anim.glb, anim.gltf, ... or anim.pc2" (sep ", ", last " or ").
std::string output_examples(OutputCommand command, const char* separator = ", ",
                            const char* last = " or ");

// InputError text for a path whose type `command` does not write: the path, the types it
// does write, and the closest extension when one is close ("did you mean").
std::string unknown_output_message(const std::string& path, OutputCommand command);

// The frame field of `path` for `format`: none for whole-animation files; optional where
// either fits (none: the run must select one frame). Throws InputError for a malformed field.
std::optional<FramePattern> output_pattern(const OutputFormat& format, const std::string& path);

// Every file a run to `path` of `format` writes for frames [range): the frame files in order
// (or the one file), then its companion. What --dry-run lists.
std::vector<std::string> output_names(const OutputFormat& format, const std::string& path,
                                      const std::optional<FramePattern>& pattern, FrameRange range);

// The bake writer for `options.path` (parses its frame field). Throws InputError for a type
// bake does not write, or options the type cannot take.
std::unique_ptr<FrameSink> make_output_sink(SinkOptions options);

}  // namespace kb

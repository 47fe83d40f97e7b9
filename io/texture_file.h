#pragma once
// The texture a bake carries to its outputs: a PNG or JPEG file, checked from its header
// before anything else is read (the size a decoder would allocate is bounded), and embedded
// byte for byte (docs/appearance.md). keybake decodes no image: glTF readers and viewers do.
#include <cstdint>
#include <optional>
#include <string>

namespace kb {

struct TextureFile {
    std::string path;
    std::string mime;   // "image/png" or "image/jpeg"
    std::string bytes;  // the file, unchanged
    uint32_t width = 0, height = 0;
};

// Largest texture accepted: 16384 x 16384 pixels and 1 GiB decoded (RGBA8).
constexpr uint32_t kMaxTextureSide = 16384;
constexpr uint64_t kMaxTextureBytes = uint64_t(1) << 30;

// Reads `path` and checks it is a PNG (IHDR) or baseline/progressive JPEG (SOF) whose
// header fits the limits above. Returns nullopt with `problem` set to one line naming the
// file and what is wrong ("cannot be read", "not a PNG or JPEG file", "4294967295 x 1
// pixels, more than the 16384 x 16384 keybake accepts", "truncated PNG header"). Never throws.
std::optional<TextureFile> read_texture_file(const std::string& path, std::string& problem);

}  // namespace kb

#pragma once
// The texture a bake carries to its outputs: a PNG or JPEG file, checked from its header
// before anything else is read (the size a decoder would allocate is bounded), and embedded
// byte for byte (docs/appearance.md). keybake's io/ decodes no image: other formats are
// converted to PNG by a TextureConverter (the renderer plugin's, installed by the command).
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

// Decodes an image that is not PNG or JPEG (TGA, BMP, TIFF, EXR, ... whatever the decoder
// reads) into an 8-bit sRGB PNG, checking its header against the limits above before any
// pixel is decoded. Returns false with `problem` set (one line naming the file). io/ decodes
// no image: the command installs one that calls the renderer plugin (OpenImageIO).
using TextureConverter = bool (*)(const std::string& path, std::string& png, std::string& problem);
void set_texture_converter(TextureConverter converter);

// The texture as glTF carries it: read_texture_file's PNG or JPEG as it is, or, for another
// format, the installed converter's PNG (mime "image/png"; `path` stays the source file).
// Without a converter such a file is a problem saying why. Never throws.
std::optional<TextureFile> read_gltf_texture(const std::string& path, std::string& problem);

}  // namespace kb

#pragma once
// Textures that glTF cannot carry (TGA, BMP, TIFF, EXR, ... anything OpenImageIO reads)
// converted to an 8-bit sRGB PNG, inside the renderer plugin: io/ decodes no image and the
// keybake binary never links OpenImageIO, so the glTF path reaches this through the plugin's
// entry point keybake_texture_to_png (cli/options.cpp installs it as io's TextureConverter).
// The entry's declaration is header-only, for the host side.
#include <string>

namespace kb {

// Opens `path` with OpenImageIO, checks the header (1 to 16384 x 16384 pixels, at most
// 1 GiB as RGBA8, the file at most 1 GiB) before decoding any pixel, decodes the first
// subimage and encodes it as PNG into `png`: grey becomes RGB, grey + alpha RGBA, more than
// four channels keep the first four; linear images (EXR, HDR, float data without a colour
// space) are encoded to sRGB, others' values are taken as sRGB already; alpha stays linear.
// Returns false with `problem` (one line naming the file) on failure. Never throws.
bool convert_texture_to_png(const std::string& path, std::string& png, std::string& problem);

constexpr unsigned texture_convert_abi() {
    return 0x54580001u ^ unsigned(sizeof(std::string) << 8);
}
using TextureConvertEntry = bool (*)(unsigned abi, const std::string& path, std::string& png,
                                     std::string& problem);
inline constexpr const char* kTextureConvertEntryName = "keybake_texture_to_png";

}  // namespace kb

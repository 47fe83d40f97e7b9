#include "io/texture_file.h"

#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace kb {

namespace {

constexpr const char* kNotPngOrJpeg =
    ": not a PNG or JPEG file (glTF embeds only those: convert it)";

std::atomic<TextureConverter> g_converter{nullptr};

uint32_t be32(const unsigned char* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}
uint32_t be16(const unsigned char* p) {
    return uint32_t(p[0]) << 8 | p[1];
}

// Width and height from a JPEG's first SOF marker, or false.
bool jpeg_size(const std::string& b, uint32_t& w, uint32_t& h) {
    const auto* d = reinterpret_cast<const unsigned char*>(b.data());
    size_t i = 2;  // after SOI
    while (i + 4 <= b.size()) {
        if (d[i] != 0xFF) return false;
        unsigned marker = d[i + 1];
        if (marker == 0xFF) {  // fill byte
            ++i;
            continue;
        }
        if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {
            i += 2;
            continue;
        }
        size_t length = be16(d + i + 2);
        if (length < 2 || i + 2 + length > b.size()) return false;
        bool sof =
            marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (sof) {
            if (length < 7) return false;
            h = be16(d + i + 5);
            w = be16(d + i + 7);
            return true;
        }
        if (marker == 0xDA || marker == 0xD9) return false;  // scan data before any SOF
        i += 2 + length;
    }
    return false;
}

}  // namespace

std::optional<TextureFile> read_texture_file(const std::string& path, std::string& problem) {
    std::error_code ec;
    auto size = std::filesystem::file_size(path, ec);
    if (ec) {
        problem = path + ": the texture cannot be read (" + ec.message() + ")";
        return std::nullopt;
    }
    // A PNG or JPEG as large as its decoded limit is far past anything real.
    if (size > kMaxTextureBytes) {
        problem = path + ": the texture file is " + std::to_string(size >> 20) +
                  " MiB, more than the 1024 MiB keybake accepts";
        return std::nullopt;
    }
    TextureFile t;
    t.path = path;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
        problem = path + ": the texture cannot be read (" + std::strerror(errno) + ")";
        return std::nullopt;
    }
    t.bytes.resize(size_t(size));
    size_t got = t.bytes.empty() ? 0 : std::fread(t.bytes.data(), 1, t.bytes.size(), f);
    std::fclose(f);
    if (got != t.bytes.size()) {
        problem = path + ": the texture cannot be read (short read)";
        return std::nullopt;
    }
    const auto* d = reinterpret_cast<const unsigned char*>(t.bytes.data());
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (t.bytes.size() >= 8 && std::memcmp(d, kPng, 8) == 0) {
        if (t.bytes.size() < 24 || std::memcmp(d + 12, "IHDR", 4) != 0) {
            problem = path + ": truncated PNG header (no IHDR chunk)";
            return std::nullopt;
        }
        t.mime = "image/png";
        t.width = be32(d + 16);
        t.height = be32(d + 20);
    } else if (t.bytes.size() >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) {
        t.mime = "image/jpeg";
        if (!jpeg_size(t.bytes, t.width, t.height)) {
            problem = path + ": corrupt JPEG (no frame header before the image data)";
            return std::nullopt;
        }
    } else {
        problem = path + kNotPngOrJpeg;
        return std::nullopt;
    }
    if (t.width == 0 || t.height == 0 || t.width > kMaxTextureSide || t.height > kMaxTextureSide ||
        uint64_t(t.width) * t.height * 4 > kMaxTextureBytes) {
        problem = path + ": " + std::to_string(t.width) + " x " + std::to_string(t.height) +
                  " pixels, outside the 1 to 16384 x 16384 keybake accepts";
        return std::nullopt;
    }
    return t;
}

void set_texture_converter(TextureConverter converter) {
    g_converter.store(converter);
}

std::optional<TextureFile> read_gltf_texture(const std::string& path, std::string& problem) {
    std::optional<TextureFile> t = read_texture_file(path, problem);
    if (t || problem != path + kNotPngOrJpeg) return t;
    TextureConverter convert = g_converter.load();
    if (!convert) {
        problem = path +
                  ": not a PNG or JPEG file, and converting it to PNG for glTF needs the renderer "
                  "plugin keybake-render.so (OpenImageIO), which this keybake does not have";
        return std::nullopt;
    }
    TextureFile out;
    out.path = path;
    out.mime = "image/png";
    if (!convert(path, out.bytes, problem)) return std::nullopt;
    const auto* d = reinterpret_cast<const unsigned char*>(out.bytes.data());
    if (out.bytes.size() < 24 || std::memcmp(d + 12, "IHDR", 4) != 0) {
        problem = path + ": the converted PNG has no header";
        return std::nullopt;
    }
    out.width = be32(d + 16);
    out.height = be32(d + 20);
    return out;
}

}  // namespace kb

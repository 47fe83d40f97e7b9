#include "render/texture_convert.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <system_error>
#include <vector>

#include "io/texture_file.h"
#include "render/image.h"
#include "render/image_files.h"

namespace kb {

namespace {

// The sRGB encoding of a linear value in [0, 1].
float srgb_encode(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

bool is_linear(const OIIO::ImageSpec& spec) {
    std::string space = spec.get_string_attribute("oiio:ColorSpace");
    std::transform(space.begin(), space.end(), space.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (space.empty())
        return spec.format.basetype == OIIO::TypeDesc::FLOAT ||
               spec.format.basetype == OIIO::TypeDesc::HALF ||
               spec.format.basetype == OIIO::TypeDesc::DOUBLE;
    return space == "linear" || space == "scene_linear" || space == "lin_srgb" ||
           space == "lin_rec709" || space == "acescg";
}

}  // namespace

bool convert_texture_to_png(const std::string& path, std::string& png, std::string& problem) {
    const std::string not_png = path + ": not a PNG or JPEG file";
    try {
        std::error_code ec;
        const auto size = std::filesystem::file_size(path, ec);
        if (ec) {
            problem = path + ": the texture cannot be read (" + ec.message() + ")";
            return false;
        }
        if (size > kMaxTextureBytes) {
            problem = path + ": the texture file is " + std::to_string(size >> 20) +
                      " MiB, more than the 1024 MiB keybake accepts";
            return false;
        }
        OIIO::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);  // straight alpha, as PNG stores it
        auto in = OIIO::ImageInput::open(path, &config);
        if (!in) {
            std::string why = OIIO::geterror();
            why.erase(std::remove(why.begin(), why.end(), '\n'), why.end());
            problem = not_png + ", and OpenImageIO cannot read it (" + why + ")";
            return false;
        }
        const OIIO::ImageSpec spec = in->spec();
        // The header, before any pixel is decoded.
        const int64_t w = spec.width, h = spec.height, nc = spec.nchannels;
        if (w < 1 || h < 1 || w > kMaxTextureSide || h > kMaxTextureSide ||
            uint64_t(w) * uint64_t(h) * 4 > kMaxTextureBytes || spec.depth > 1) {
            problem = path + ": " + std::to_string(w) + " x " + std::to_string(h) +
                      " pixels, outside the 1 to 16384 x 16384 keybake accepts";
            return false;
        }
        if (nc < 1 || nc > 64) {
            problem = path + ": " + std::to_string(nc) + " channels, not an image keybake reads";
            return false;
        }
        const bool linear = is_linear(spec);
        const int out_channels = nc == 2 || nc >= 4 ? 4 : 3;
        const int read_channels = int(std::min<int64_t>(nc, 4));
        std::vector<float> pixels(size_t(w) * size_t(h) * size_t(read_channels));
        if (!in->read_image(0, 0, 0, read_channels, OIIO::TypeDesc::FLOAT, pixels.data()) ||
            in->has_error()) {
            std::string why = in->geterror();
            why.erase(std::remove(why.begin(), why.end(), '\n'), why.end());
            problem = path + ": the texture does not decode (" + why + ")";
            return false;
        }
        in->close();
        Image image(int(w), int(h), out_channels);
        auto byte = [](float x) {
            if (!std::isfinite(x)) x = 0;
            return uint8_t(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
        };
        for (size_t i = 0, n = size_t(w) * size_t(h); i < n; ++i) {
            const float* p = pixels.data() + i * size_t(read_channels);
            uint8_t* q = image.pixels.data() + i * size_t(out_channels);
            float rgb[3] = {p[0], p[0], p[0]};
            float alpha = 1;
            if (read_channels >= 3) rgb[1] = p[1], rgb[2] = p[2];
            if (read_channels == 2) alpha = p[1];
            if (read_channels == 4) alpha = p[3];
            for (int c = 0; c < 3; ++c) q[c] = byte(linear ? srgb_encode(rgb[c]) : rgb[c]);
            if (out_channels == 4) q[3] = byte(alpha);
        }
        PngSettings settings;
        settings.compression = 6;
        settings.filter = 0;  // the library's adaptive choice: a texture is kept, not streamed
        std::vector<unsigned char> bytes = encode_png(image, out_channels == 4, settings, path);
        png.assign(bytes.begin(), bytes.end());
        return true;
    } catch (const std::exception& e) {
        problem = path + ": the texture cannot be converted to PNG (" + e.what() + ")";
        return false;
    }
}

}  // namespace kb

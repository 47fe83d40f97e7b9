#include "render/label_text.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"

namespace kb {

namespace {

const char* const kFontPaths[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",  // Debian, Ubuntu: fonts-dejavu-core
    "/usr/share/fonts/TTF/DejaVuSans.ttf",              // Arch
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",           // Fedora (dejavu-sans-fonts)
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
};

// The ink rows of text_size("Ag"): the font's usual ascent and descent at `size`.
OIIO::ROI reference_box(const std::string& font, int size) {
    OIIO::ROI roi = OIIO::ImageBufAlgo::text_size("Agjy|", size, font);
    if (!roi.defined()) throw OutputError(font + ": OpenImageIO cannot use this font");
    return roi;
}

}  // namespace

std::string find_label_font() {
    if (const char* env = std::getenv("KEYBAKE_FONT"); env && *env) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(env, ec))
            throw UnavailableError(std::string("KEYBAKE_FONT=") + env +
                                   ": no such font file (labels and contact sheets need a "
                                   "TrueType font)");
        return env;
    }
    for (const char* path : kFontPaths) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(path, ec)) return path;
    }
    throw UnavailableError(std::string("no font for labels and contact sheets: ") + kFontPaths[0] +
                           " is missing (Debian/Ubuntu: apt install fonts-dejavu-core), or set "
                           "KEYBAKE_FONT to a .ttf file");
}

int label_size_for(int height) {
    return std::max(12, height / 30);
}

int TextPainter::width(const std::string& text, int size) const {
    if (text.empty()) return 0;
    OIIO::ROI roi = OIIO::ImageBufAlgo::text_size(text, size, font_);
    if (!roi.defined()) throw OutputError(font_ + ": OpenImageIO cannot use this font");
    return roi.xend;  // from the baseline's left end to the right of the last glyph's ink
}

int TextPainter::ascent(int size) const {
    return -reference_box(font_, size).ybegin;
}

int TextPainter::descent(int size) const {
    return reference_box(font_, size).yend;
}

void TextPainter::draw(Image& image, int x, int baseline, const std::string& text, int size,
                       const float rgba[4]) const {
    if (text.empty()) return;
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf buf(spec, image.pixels.data());  // draws straight into the image
    float colour[4] = {rgba[0], rgba[1], rgba[2], rgba[3]};
    if (!OIIO::ImageBufAlgo::render_text(buf, x, baseline, text, size, font_,
                                         OIIO::cspan<float>(colour, size_t(image.channels))))
        throw OutputError(font_ + ": cannot draw text: " + buf.geterror());
}

void TextPainter::draw_corner_label(Image& image, const std::string& text, LabelCorner corner,
                                    int size) const {
    if (text.empty()) return;
    if (size <= 0) size = label_size_for(image.height);
    const int margin = size / 2, pad = std::max(2, size / 4);
    const int up = ascent(size), down = descent(size);
    const int w = width(text, size) + 2 * pad, h = up + down + 2 * pad;
    const bool right = corner == LabelCorner::top_right || corner == LabelCorner::bottom_right;
    const bool bottom = corner == LabelCorner::bottom_left || corner == LabelCorner::bottom_right;
    const int x0 = right ? image.width - margin - w : margin;
    const int y0 = bottom ? image.height - margin - h : margin;
    // The box: black at 55 % over the pixels (straight alpha).
    const float box = 0.55f;
    for (int y = std::max(0, y0); y < std::min(image.height, y0 + h); ++y)
        for (int x = std::max(0, x0); x < std::min(image.width, x0 + w); ++x) {
            uint8_t* p = image.at(x, y);
            float a = image.channels == 4 ? p[3] / 255.0f : 1.0f;
            float out_a = box + a * (1 - box);
            for (int c = 0; c < 3; ++c) p[c] = uint8_t(std::lround(p[c] * a * (1 - box) / out_a));
            if (image.channels == 4) p[3] = uint8_t(std::lround(out_a * 255));
        }
    const float white[4] = {1, 1, 1, 1};
    draw(image, x0 + pad, y0 + pad + up, text, size, white);
}

std::string TextPainter::fit(const std::string& text, int size, int max_width) const {
    if (width(text, size) <= max_width) return text;
    std::string cut = text;
    while (!cut.empty()) {
        // Drop one UTF-8 character: its continuation bytes, then its lead byte.
        while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80)
            cut.pop_back();
        if (!cut.empty()) cut.pop_back();
        if (width(cut + "\u2026", size) <= max_width) return cut + "\u2026";
    }
    return cut;
}

}  // namespace kb

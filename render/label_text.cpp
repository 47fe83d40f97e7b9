#include "render/label_text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "core/error.h"

namespace kb {

namespace {

const char* const kFontPaths[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",  // Debian, Ubuntu: fonts-dejavu-core
    "/usr/share/fonts/TTF/DejaVuSans.ttf",              // Arch
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",           // Fedora (dejavu-sans-fonts)
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
};

}  // namespace

// A byte that does not begin or continue a well-formed sequence (overlong, a surrogate,
// past U+10FFFF) is U+FFFD, as a viewer shows it.
std::vector<char32_t> utf8_code_points(const std::string& text) {
    std::vector<char32_t> out;
    const auto* b = reinterpret_cast<const unsigned char*>(text.data());
    const size_t n = text.size();
    for (size_t i = 0; i < n;) {
        const unsigned char c = b[i];
        const int len = c < 0x80         ? 1
                        : (c >> 5) == 6  ? 2
                        : (c >> 4) == 14 ? 3
                        : (c >> 3) == 30 ? 4
                                         : 0;
        char32_t cp = len == 1 ? c : len == 2 ? c & 0x1F : len == 3 ? c & 0x0F : c & 0x07;
        int k = 1;
        while (len > 1 && k < len && i + k < n && (b[i + k] & 0xC0) == 0x80)
            cp = cp << 6 | (b[i + k++] & 0x3F);
        static const char32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
        if (len == 0 || k < len || cp < least[len] || cp > 0x10FFFF ||
            (cp >= 0xD800 && cp <= 0xDFFF)) {
            out.push_back(0xFFFD);
            i += std::max(k, 1);
        } else {
            out.push_back(cp);
            i += size_t(len);
        }
    }
    return out;
}

// One FreeType face of the font, used by one thread at a time.
struct TextPainter::Face {
    FT_Library library = nullptr;
    FT_Face face = nullptr;
    std::mutex mutex;
    ~Face() {
        if (face) FT_Done_Face(face);
        if (library) FT_Done_FreeType(library);
    }
};

TextPainter::TextPainter(std::string font)
    : font_(std::move(font)), face_(std::make_shared<Face>()) {
    if (FT_Init_FreeType(&face_->library) != 0)
        throw OutputError("FreeType cannot start (labels and contact sheets)");
    if (FT_New_Face(face_->library, font_.c_str(), 0, &face_->face) != 0)
        throw OutputError(font_ + ": FreeType cannot read this font");
}

// Walks the glyphs of `text` at `size` pixels with the pen's origin at (0, 0), calling
// glyph(bitmap, left, top) at each (the bitmap's top-left at (pen + left, -top)): each
// glyph's advance, no kerning.
template <class F>
void TextPainter::each_glyph(const std::string& text, int size, F&& glyph) const {
    std::lock_guard<std::mutex> lock(face_->mutex);
    FT_Face face = face_->face;
    if (FT_Set_Pixel_Sizes(face, 0, FT_UInt(std::max(1, size))) != 0)
        throw OutputError(font_ + ": FreeType cannot size this font to " + std::to_string(size) +
                          " pixels");
    int pen = 0;
    for (char32_t cp : utf8_code_points(text)) {
        if (FT_Load_Char(face, cp, FT_LOAD_RENDER) != 0) continue;  // drawn as nothing
        const FT_GlyphSlot slot = face->glyph;
        glyph(slot->bitmap, pen + slot->bitmap_left, slot->bitmap_top);
        pen += int(slot->advance.x >> 6);
    }
}

// The ink of `text` at `size`: x from the pen's start to the right of the last ink, y from
// the highest ink row (negative: above the baseline) to below the lowest.
TextPainter::Ink TextPainter::ink(const std::string& text, int size) const {
    Ink box{0, 0, 0, 0};
    bool any = false;
    each_glyph(text, size, [&](const FT_Bitmap& bitmap, int left, int top) {
        if (bitmap.width == 0 || bitmap.rows == 0) return;
        const int x1 = left + int(bitmap.width), y0 = -top, y1 = -top + int(bitmap.rows);
        box.x0 = any ? std::min(box.x0, left) : left;
        box.x1 = any ? std::max(box.x1, x1) : x1;
        box.y0 = any ? std::min(box.y0, y0) : y0;
        box.y1 = any ? std::max(box.y1, y1) : y1;
        any = true;
    });
    return box;
}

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
    return ink(text, size).x1;  // from the baseline's left end to the right of the last ink
}

// The ink rows of "Agjy|": the font's usual ascent (-y0) and descent (y1) at `size`.
TextPainter::Ink TextPainter::reference_ink(int size) const {
    return ink("Agjy|", size);
}

int TextPainter::ascent(int size) const {
    return -reference_ink(size).y0;
}

int TextPainter::descent(int size) const {
    return reference_ink(size).y1;
}

void TextPainter::draw(Image& image, int x, int baseline, const std::string& text, int size,
                       const float rgba[4]) const {
    if (text.empty()) return;
    const int channels = image.channels;
    each_glyph(text, size, [&](const FT_Bitmap& bitmap, int left, int top) {
        if (bitmap.pixel_mode != FT_PIXEL_MODE_GRAY) return;
        for (int row = 0; row < int(bitmap.rows); ++row) {
            const int y = baseline - top + row;
            if (y < 0 || y >= image.height) continue;
            const unsigned char* coverage = bitmap.buffer + ptrdiff_t(row) * bitmap.pitch;
            for (int col = 0; col < int(bitmap.width); ++col) {
                const int px = x + left + col;
                if (px < 0 || px >= image.width || coverage[col] == 0) continue;
                // Blended by coverage and the colour's alpha (straight alpha), as OpenImageIO's
                // render_text did.
                const float a = coverage[col] / 255.0f * rgba[3];
                uint8_t* p = image.at(px, y);
                for (int c = 0; c < std::min(channels, 3); ++c)
                    p[c] = uint8_t(std::lround(rgba[c] * 255 * a + p[c] * (1 - a)));
                if (channels == 4) p[3] = uint8_t(std::lround(255 * a + p[3] * (1 - a)));
            }
        }
    });
}

void TextPainter::draw_corner_label(Image& image, const std::string& text, LabelCorner corner,
                                    int size) const {
    if (text.empty()) return;
    if (size <= 0) size = label_size_for(image.height);
    const int margin = size / 2, pad = std::max(2, size / 4);
    const Ink reference = reference_ink(size);  // once per label: it draws every frame
    const int up = -reference.y0, down = reference.y1;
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

std::string TextPainter::fit_middle(const std::string& text, int size, int max_width,
                                    const std::string& tail) const {
    if (width(text + tail, size) <= max_width) return text + tail;
    // The byte offset of each UTF-8 character of `text`, and its end.
    std::vector<size_t> starts;
    for (size_t i = 0; i < text.size(); ++i)
        if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) starts.push_back(i);
    const size_t n = starts.size();
    starts.push_back(text.size());
    // Keep the first `head` and the last `end` characters, one fewer in turn (the head keeps
    // the odd one).
    size_t head = (n + 1) / 2, end = n / 2;
    while (head + end > 0) {
        if (head > end)
            --head;
        else
            --end;
        std::string cut = text.substr(0, starts[head]) + "\u2026" + text.substr(starts[n - end]);
        if (width(cut + tail, size) <= max_width) return cut + tail;
    }
    return fit(text + tail, size, max_width);
}

}  // namespace kb

#pragma once
// Text drawn into images: the contact sheet's captions and the --label burned into frames.
// Through FreeType with a TrueType font found by path at run time: $KEYBAKE_FONT, else DejaVu
// Sans from Debian's fonts-dejavu-core. Any Unicode text (UTF-8) the font covers is drawn as
// given: accented and non-Latin file names, lower case. (Not OpenImageIO's render_text: the
// UTF-8 decoder of OpenImageIO 2.4, Debian 12's, keeps only a character's last byte, so "é"
// came out as ")".)
#include <memory>
#include <string>
#include <vector>

#include "render/image.h"

namespace kb {

// The font file: $KEYBAKE_FONT when set (it must exist), else the first of DejaVu Sans's
// usual paths that exists. Throws UnavailableError naming what was looked for and the
// package that provides it.
std::string find_label_font();

enum class LabelCorner { top_left, top_right, bottom_left, bottom_right };

class TextPainter {
public:
    // Opens `font`; throws OutputError when FreeType cannot read it.
    explicit TextPainter(std::string font);

    // Pixel extent of `text` at `size` (nominal pixel height): its advance width, and the
    // font's ascent and descent at that size (the same for every text, so boxes line up).
    int width(const std::string& text, int size) const;
    int ascent(int size) const;
    int descent(int size) const;

    // Draws `text` with the left end of its baseline at (x, baseline), blended with its
    // anti-aliased coverage; rgba in 0..1. Clipped to the image. Throws OutputError.
    void draw(Image& image, int x, int baseline, const std::string& text, int size,
              const float rgba[4]) const;

    // A review label in a corner of `image`: white text on a translucent dark box, `size`
    // pixels high (<= 0: from the image height), a margin of half the size from the edges.
    void draw_corner_label(Image& image, const std::string& text, LabelCorner corner,
                           int size = 0) const;

    // `text` cut at a character boundary with "…" appended so that it fits `max_width`.
    std::string fit(const std::string& text, int size, int max_width) const;
    // `text` + `tail` fitted to `max_width` by cutting `text` in its middle ("wa…01" + `tail`:
    // names that differ at their end stay apart); when even "…" + `tail` is too wide, fit().
    std::string fit_middle(const std::string& text, int size, int max_width,
                           const std::string& tail) const;

    const std::string& font() const { return font_; }

private:
    struct Face;
    struct Ink {
        int x0, x1, y0, y1;
    };
    template <class F>
    void each_glyph(const std::string& text, int size, F&& glyph) const;
    Ink ink(const std::string& text, int size) const;
    Ink reference_ink(int size) const;

    std::string font_;
    std::shared_ptr<Face> face_;
};

// The Unicode code points of UTF-8 `text`, U+FFFD for each byte that is not part of a
// well-formed sequence.
std::vector<char32_t> utf8_code_points(const std::string& text);

// The label size for an image `height` pixels high: 1/30 of it, at least 12.
int label_size_for(int height);

}  // namespace kb

#pragma once
// Text for labels (the contact sheet): a built-in 5x7 pixel font, so labels need no font
// files and come out the same on every machine. Letters are drawn as capitals.
#include <string>

#include "render/image.h"

namespace kb {

// Pixel width of `text` at `scale` (each glyph cell is 6 x 8 pixels before scaling).
int label_width(const std::string& text, int scale);

// Draws `text` with its top-left corner at (x, y); clipped to the image. rgb in 0..255.
void draw_label(Image& image, int x, int y, const std::string& text, int scale,
                const uint8_t rgb[3]);

}  // namespace kb

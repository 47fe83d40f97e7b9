#pragma once
// An 8-bit image in memory: rows top to bottom, channels interleaved (RGBA or RGB).
#include <cstdint>
#include <vector>

namespace kb {

struct Image {
    int width = 0, height = 0, channels = 4;
    std::vector<uint8_t> pixels;  // width * height * channels

    Image() = default;
    Image(int w, int h, int c) : width(w), height(h), channels(c), pixels(size_t(w) * h * c) {}
    uint8_t* at(int x, int y) { return pixels.data() + (size_t(y) * width + x) * channels; }
    const uint8_t* at(int x, int y) const {
        return pixels.data() + (size_t(y) * width + x) * channels;
    }
};

}  // namespace kb

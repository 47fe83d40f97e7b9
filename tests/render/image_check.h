#pragma once
// Image comparison for the rendering tests, and the place failed images go so a person can
// look at them: <build>/render-test-artifacts/<name>.actual.png, .diff.png (and .expected.png).
//
// Tolerance (documented in docs/render.md): images of the same size match when at most 0.5%
// of their pixels differ by more than 24 (of 255) in some channel and the mean absolute
// difference over all channels is under 1.0. Renders from one build are byte-identical; the
// slack is for other Mesa/LLVM versions and CPU vector widths, which move edge pixels.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/image.h"
#include "render/image_files.h"

namespace kb::test {

struct ImageDifference {
    bool same_size = false;
    double mean = 0;           // mean absolute difference over every channel value
    double over_fraction = 0;  // fraction of pixels with some channel off by more than 24
    int max = 0;
    Image diff;  // |a - b| per channel, amplified 4x, alpha opaque
};

inline ImageDifference compare_images(const Image& a, const Image& b) {
    ImageDifference d;
    d.same_size = a.width == b.width && a.height == b.height && a.channels == b.channels;
    if (!d.same_size) return d;
    d.diff = Image(a.width, a.height, a.channels);
    size_t over = 0, pixels = size_t(a.width) * a.height;
    double sum = 0;
    for (size_t i = 0; i < pixels; ++i) {
        int worst = 0;
        for (int c = 0; c < a.channels; ++c) {
            size_t k = i * a.channels + c;
            int v = std::abs(int(a.pixels[k]) - int(b.pixels[k]));
            sum += v;
            worst = std::max(worst, v);
            d.diff.pixels[k] = uint8_t(std::min(255, 4 * v));
            if (c == 3) d.diff.pixels[k] = 255;
        }
        d.max = std::max(d.max, worst);
        if (worst > 24) ++over;
    }
    d.mean = sum / double(pixels * a.channels);
    d.over_fraction = double(over) / double(pixels);
    return d;
}

inline bool within_tolerance(const ImageDifference& d) {
    return d.same_size && d.over_fraction <= 0.005 && d.mean < 1.0;
}

inline std::string artifact_dir() {
#ifdef KEYBAKE_RENDER_ARTIFACTS
    return KEYBAKE_RENDER_ARTIFACTS;
#else
    return (std::filesystem::temp_directory_path() / "keybake-render-test-artifacts").string();
#endif
}

// Saves actual (and the difference, and the expected image when given) for a person.
// Returns the directory written to, for the failure message.
inline std::string save_artifacts(const std::string& name, const Image& actual,
                                  const Image* expected, const ImageDifference* d) {
    std::string dir = artifact_dir();
    PngSettings png;
    write_png(dir + "/" + name + ".actual.png", actual, actual.channels == 4, png);
    if (expected)
        write_png(dir + "/" + name + ".expected.png", *expected, expected->channels == 4, png);
    if (d && d->same_size) write_png(dir + "/" + name + ".diff.png", d->diff, false, png);
    return dir;
}

inline Image mirrored(const Image& a) {
    Image m(a.width, a.height, a.channels);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            std::copy(a.at(x, y), a.at(x, y) + a.channels, m.at(a.width - 1 - x, y));
    return m;
}

}  // namespace kb::test

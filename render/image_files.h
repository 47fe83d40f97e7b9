#pragma once
// Images to files through OpenImageIO, atomically: encoded in memory (PNG) or streamed
// (GIF) into a temporary file beside the target, fsynced and renamed only when complete.
// OIIO 2.4 can report success from write_image/close with the error only in geterror()
// (a full disk leaves a truncated file), so every call is checked with has_error().
#include <memory>
#include <string>
#include <vector>

#include "render/image.h"

namespace kb {

struct PngSettings {
    int compression = 1;  // zlib level 0..9
    // libpng row filter flags (PNG_FILTER_NONE = 8, SUB 16, UP 32, AVG 64, PAETH 128); 0: the
    // library's adaptive choice. "none" with level 1 costs a fraction of the default.
    int filter = 8;
};

// PNG bytes of `image`; alpha = false drops its 4th channel (written as RGB). Throws
// OutputError mentioning `name`.
std::vector<unsigned char> encode_png(const Image& image, bool alpha, const PngSettings& settings,
                                      const std::string& name);

// encode_png, then an atomic write to `path` (directories created). Throws OutputError.
void write_png(const std::string& path, const Image& image, bool alpha,
               const PngSettings& settings);

// An animated GIF, looping forever, written frame by frame (nothing is held in memory but
// the frame being encoded). The file appears at `path` only on commit().
class GifFile {
public:
    GifFile(std::string path, double fps);
    ~GifFile();
    GifFile(const GifFile&) = delete;
    GifFile& operator=(const GifFile&) = delete;

    void append(const Image& image);  // RGBA or RGB; GIF stores RGB with a palette per frame
    void commit();
    const std::string& path() const { return path_; }

private:
    struct State;
    std::unique_ptr<State> state_;
    std::string path_;
    double fps_;
    int frames_ = 0;
};

// Reads an 8-bit image (channels as stored). Throws std::runtime_error (tests, bench).
Image read_image(const std::string& path);

}  // namespace kb

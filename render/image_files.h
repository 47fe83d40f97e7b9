#pragma once
// Images to files through OpenImageIO, atomically: encoded in memory (PNG) or streamed
// (GIF) into a temporary file beside the target, fsynced and renamed only when complete.
// OIIO 2.4 can report success from write_image/close with the error only in geterror()
// (a full disk leaves a truncated file), so every call is checked with has_error().
#include <cstdint>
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

// An animated GIF, looping forever, written frame by frame: nothing is held in memory but
// the frame being encoded and the last one appended (kept back until the next one, or
// commit(), settles how long it stays on). The file appears at `path` only on commit().
//
// GIF delays are whole hundredths of a second (cs). Frame i is due at t(i) = round(i * 100 /
// fps) cs and the animation lasts t(N) cs; each frame's delay runs to the next one's time, so
// the rounding does not add up (30 fps: 3, 4, 3, 3, 4, 3, ...). Browsers play a delay under
// 2 cs as 10 cs, so no delay is shorter: above 50 fps a frame is shown at its time or, after
// a 2 cs frame, at most 1 cs late, and dropped when the next one is due by then. About 50
// frames a second are kept and the duration stays t(N); warnings() then says so.
class GifFile {
public:
    GifFile(std::string path, double fps);  // fps: finite, > 0 (OutputError otherwise)
    ~GifFile();
    GifFile(const GifFile&) = delete;
    GifFile& operator=(const GifFile&) = delete;

    void append(const Image& image);  // RGBA or RGB; GIF stores RGB with a palette per frame
    void commit();
    const std::string& path() const { return path_; }
    // After commit(): what the GIF shows differently from the frames given (dropped frames).
    const std::vector<std::string>& warnings() const { return warnings_; }

private:
    int64_t due(int64_t frame) const;  // t(frame), in cs
    void send(const Image& image, int64_t delay);

    struct State;
    std::unique_ptr<State> state_;
    std::string path_;
    double fps_;
    int64_t frames_ = 0;  // appended
    int64_t sent_ = 0;    // given to the encoder
    int64_t dropped_ = 0;
    bool held_ = false;       // state_->held is the last frame kept, not yet sent
    int64_t held_start_ = 0;  // its time on screen, in cs
    std::vector<std::string> warnings_;
};

// Reads an 8-bit image (channels as stored). Throws std::runtime_error (tests, bench).
Image read_image(const std::string& path);

}  // namespace kb

#pragma once
// One video file (MP4, QuickTime, WebM) written frame by frame through FFmpeg's libraries
// (libavcodec, libavformat, libswscale): RGB(A) frames converted to BT.709 limited-range
// YUV 4:2:0 (with alpha: YUVA, VP9 in WebM only), one encoded frame per frame given, timed
// 0, 1/fps, 2/fps, ... on the exact rational rate. Written to a temporary file beside the
// target (io/atomic_file) and renamed into place only by commit(), after the trailer (and
// MP4's +faststart pass, which moves the index before the data); destroyed before that, it
// removes the temporary, so an interrupted render leaves no video and no partial file.
#include <cstdint>
#include <memory>
#include <string>

#include "render/image.h"
#include "render/video_settings.h"

namespace kb {

class VideoFile {
public:
    // Throws UnavailableError when this libavcodec lacks the encoder, OutputError when the
    // file cannot be started. width and height must be even.
    VideoFile(std::string path, int width, int height, const VideoSettings& settings);
    ~VideoFile();
    VideoFile(const VideoFile&) = delete;
    VideoFile& operator=(const VideoFile&) = delete;

    void append(const Image& image);  // RGBA or RGB, width x height. Throws OutputError.
    void commit();                    // flushes the encoder, writes the trailer, renames
    const std::string& path() const { return path_; }
    int64_t frames() const { return frames_; }

private:
    void drain();

    struct State;
    std::unique_ptr<State> state_;
    std::string path_;
    int width_, height_;
    int64_t frames_ = 0;
};

// The FFmpeg libraries this plugin was built with: "libavcodec 59.37.100, ...".
std::string video_library_versions();

}  // namespace kb

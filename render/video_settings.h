#pragma once
// What a video output (-o anim.mp4, anim.mov, anim.webm) is encoded with, as plain data and
// header-only functions: the CLI checks --video-codec, --crf, the size and alpha with them
// before a pose is read (it never links FFmpeg), the plugin encodes with them
// (render/video_file.cpp).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace kb {

struct VideoCodec {
    const char* name;     // --video-codec
    const char* encoder;  // libavcodec's encoder
    int crf_min, crf_max, crf_default;
    const char* crf_note;  // what the ends of the scale mean
};

// H.264 through x264 (ffmpeg's default CRF 23), VP9 through libvpx (constant quality, the
// CRF 31 that Google suggests for 720p).
inline constexpr VideoCodec kVideoCodecs[] = {
    {"h264", "libx264", 0, 51, 23, "0 lossless, 51 smallest"},
    {"vp9", "libvpx-vp9", 0, 63, 31, "0 best, 63 smallest"},
};

inline const VideoCodec* find_video_codec(const std::string& name) {
    for (const VideoCodec& c : kVideoCodecs)
        if (name == c.name) return &c;
    return nullptr;
}

// The codecs a container takes, the default first. `container` is the output row's name.
inline std::vector<std::string> video_codecs_for(const std::string& container) {
    if (container == "mp4") return {"h264", "vp9"};
    if (container == "mov") return {"h264"};
    if (container == "webm") return {"vp9"};
    return {};
}

inline bool is_video_format(const std::string& format) {
    return !video_codecs_for(format).empty();
}

// Only VP9 in WebM carries alpha (libvpx encodes it as a second plane, WebM's
// BlockAdditional; browsers play it).
inline bool video_has_alpha(const std::string& container, const std::string& codec) {
    return container == "webm" && codec == "vp9";
}

struct VideoRate {
    int num = 30, den = 1;
    double value() const { return double(num) / den; }
};

// --fps as the exact rational the video is timed with: whole rates as n/1, the NTSC rates
// typed as decimals (29.97, 23.976, 59.94, 47.952, 119.88) as n*1000/1001, others the
// fraction with the smallest denominator up to 1000 that equals them (12.5: 25/2). Returns
// {0, 0} when there is none.
inline VideoRate video_rate(double fps) {
    if (!std::isfinite(fps) || fps <= 0 || fps > 1000000) return {0, 0};
    double whole = std::round(fps);
    if (std::fabs(fps - whole) < 1e-9 * fps) return {int(whole), 1};
    double ntsc = std::round(fps * 1.001);
    if (ntsc >= 1 && std::fabs(fps - ntsc * 1000 / 1001) < 5e-4 && ntsc * 1000 < 2e9)
        return {int(ntsc * 1000), 1001};
    for (int den = 2; den <= 1000; ++den) {
        double num = std::round(fps * den);
        if (num >= 1 && num < 2e9 && std::fabs(fps - num / den) < 1e-9 * fps)
            return {int(num), den};
    }
    return {0, 0};
}

struct VideoSettings {
    std::string container;  // "mp4", "mov", "webm": the output row
    std::string codec;      // "h264", "vp9"
    int crf = -1;           // < 0: the codec's default
    bool alpha = false;     // VP9 in WebM with an alpha plane (--background transparent)
    VideoRate rate;
};

}  // namespace kb

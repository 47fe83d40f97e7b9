#pragma once
// Reading videos back in the tests, through FFmpeg's command-line tools (Debian's ffmpeg
// package, scripts/install-test-deps.sh): ffprobe for the stream's facts, ffmpeg to decode
// every frame to raw RGB (or the alpha plane) on a pipe, independent of keybake's encoder.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/image.h"
#include "tests/support/fixtures.h"

namespace kb::test {

inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

inline bool have_tool(const std::string& name) {
    return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

inline bool keybake_has_video() {
    static bool yes = run_keybake({"--version"}).out.find("\nvideo: yes") != std::string::npos;
    return yes;
}

// stdout of a shell command (stderr to the test's own).
inline std::string command_output(const std::string& command) {
    std::string out;
    FILE* p = popen(command.c_str(), "r");
    if (!p) return out;
    char buf[1 << 16];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    pclose(p);
    return out;
}

struct VideoProbe {
    std::string codec, pix_fmt, r_frame_rate, avg_frame_rate;
    std::string color_range, color_space, color_primaries, color_transfer, alpha_mode;
    int width = 0, height = 0;
    int64_t frames = -1;  // decoded (ffprobe -count_frames)
    int64_t duration_ts = -1;
    int64_t tb_num = 0, tb_den = 0;
    double duration = NAN, format_duration = NAN;
};

inline VideoProbe probe_video(const std::string& path) {
    std::string out = command_output(
        "ffprobe -v error -count_frames -select_streams v:0 "
        "-show_streams -show_format -of json " +
        shell_quote(path));
    VideoProbe v;
    nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
    if (j.is_discarded() || !j.contains("streams") || j["streams"].empty()) return v;
    const nlohmann::json& s = j["streams"][0];
    auto str = [&](const char* key) { return s.contains(key) ? s[key].get<std::string>() : ""; };
    v.codec = str("codec_name");
    v.pix_fmt = str("pix_fmt");
    v.r_frame_rate = str("r_frame_rate");
    v.avg_frame_rate = str("avg_frame_rate");
    v.color_range = str("color_range");
    v.color_space = str("color_space");
    v.color_primaries = str("color_primaries");
    v.color_transfer = str("color_transfer");
    v.width = s.value("width", 0);
    v.height = s.value("height", 0);
    if (s.contains("nb_read_frames")) v.frames = std::stoll(s["nb_read_frames"].get<std::string>());
    if (s.contains("duration_ts")) v.duration_ts = s["duration_ts"].get<int64_t>();
    if (s.contains("duration")) v.duration = std::stod(s["duration"].get<std::string>());
    std::string tb = str("time_base");
    if (size_t slash = tb.find('/'); slash != std::string::npos) {
        v.tb_num = std::stoll(tb.substr(0, slash));
        v.tb_den = std::stoll(tb.substr(slash + 1));
    }
    if (s.contains("tags") && s["tags"].contains("alpha_mode"))
        v.alpha_mode = s["tags"]["alpha_mode"].get<std::string>();
    if (j.contains("format") && j["format"].contains("duration"))
        v.format_duration = std::stod(j["format"]["duration"].get<std::string>());
    return v;
}

inline std::vector<Image> split_frames(const std::string& bytes, int w, int h, int channels) {
    std::vector<Image> frames;
    const size_t size = size_t(w) * h * channels;
    for (size_t at = 0; at + size <= bytes.size(); at += size) {
        Image image(w, h, channels);
        std::copy(bytes.begin() + at, bytes.begin() + at + size, image.pixels.begin());
        frames.push_back(std::move(image));
    }
    return frames;
}

// Every frame as RGB, the YUV read as BT.709 limited range (what the stream is tagged as).
inline std::vector<Image> decode_video_rgb(const std::string& path, int w, int h) {
    std::string bytes = command_output(
        "ffmpeg -v error -i " + shell_quote(path) +
        " -vf scale=in_color_matrix=bt709:in_range=tv:flags=accurate_rnd+full_chroma_int "
        "-vsync passthrough -f rawvideo -pix_fmt rgb24 -");
    return split_frames(bytes, w, h, 3);
}

// Every frame's alpha plane (VP9 in WebM: decoded with libvpx, which reads the alpha).
inline std::vector<Image> decode_video_alpha(const std::string& path, int w, int h) {
    std::string bytes = command_output("ffmpeg -v error -c:v libvpx-vp9 -i " + shell_quote(path) +
                                       " -vf alphaextract -vsync passthrough -f rawvideo "
                                       "-pix_fmt gray -");
    return split_frames(bytes, w, h, 1);
}

// PSNR over the RGB channels of two images of the same size (any of them RGB or RGBA).
inline double psnr_rgb(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) return 0;
    double sum = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) {
                double d = double(a.at(x, y)[c]) - double(b.at(x, y)[c]);
                sum += d * d;
            }
    double mse = sum / (double(a.width) * a.height * 3);
    return mse == 0 ? 99 : 10 * std::log10(255.0 * 255.0 / mse);
}

// The types of an MP4/QuickTime file's top-level boxes, in file order.
inline std::vector<std::string> mp4_top_level_boxes(const std::string& path) {
    std::vector<std::string> boxes;
    std::ifstream in(path, std::ios::binary);
    in.seekg(0, std::ios::end);
    const uint64_t end = uint64_t(in.tellg());
    uint64_t at = 0;
    while (at + 8 <= end) {
        unsigned char h[16];
        in.seekg(std::streamoff(at));
        in.read(reinterpret_cast<char*>(h), 8);
        uint64_t size = uint64_t(h[0]) << 24 | uint64_t(h[1]) << 16 | uint64_t(h[2]) << 8 | h[3];
        boxes.push_back(std::string(reinterpret_cast<char*>(h) + 4, 4));
        if (size == 1) {  // 64-bit size
            in.read(reinterpret_cast<char*>(h + 8), 8);
            size = 0;
            for (int i = 8; i < 16; ++i) size = size << 8 | h[i];
        } else if (size == 0) {
            size = end - at;  // to the end of the file
        }
        if (size < 8) break;
        at += size;
    }
    return boxes;
}

}  // namespace kb::test

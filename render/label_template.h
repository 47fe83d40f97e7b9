#pragma once
// --label TEXT: the text burned into every frame, with placeholders filled in per frame.
// Header-only: the CLI checks the text before a pose is read, the plugin fills it in.
//
//   {frame}   the global frame number        {time}   the frame's time, seconds (0.000)
//   {frames}  the frames of the whole run    {scheme} the interpolation scheme
//   {pose}    the file name of the keyframe weighted most in the frame (the turntable's pose)
//   {key}     "key K" when the frame is at keyframe K's time (or shows keyframe K), else empty
//   {{ }}     literal braces
#include <cstdint>
#include <cstdio>
#include <string>

namespace kb {

struct LabelFields {
    int64_t frame = 0, frames = 0;
    double time = 0;
    std::string scheme, pose;
    int key = -1;  // -1: not on a keyframe
};

inline constexpr const char* kLabelPlaceholders = "{frame} {frames} {time} {scheme} {pose} {key}";

// Expands `text`; with fields null only checks it. Returns false and sets `error` (the
// offending part) for an unknown placeholder or an unmatched brace.
inline bool expand_label(const std::string& text, const LabelFields* fields, std::string& out,
                         std::string& error) {
    out.clear();
    for (size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
            out += c;
            ++i;
            continue;
        }
        if (c == '}') {
            error = "a '}' without its '{' (write }} for a brace)";
            return false;
        }
        if (c != '{') {
            out += c;
            continue;
        }
        size_t end = text.find('}', i);
        if (end == std::string::npos) {
            error = "a '{' without its '}' (write {{ for a brace)";
            return false;
        }
        std::string name = text.substr(i + 1, end - i - 1);
        i = end;
        char number[64];
        if (name == "frame" || name == "frames") {
            long long v = fields ? (name == "frame" ? fields->frame : fields->frames) : 0;
            std::snprintf(number, sizeof number, "%lld", v);
            out += number;
        } else if (name == "time") {
            std::snprintf(number, sizeof number, "%.3f", fields ? fields->time : 0.0);
            out += number;
        } else if (name == "scheme") {
            if (fields) out += fields->scheme;
        } else if (name == "pose") {
            if (fields) out += fields->pose;
        } else if (name == "key") {
            if (fields && fields->key >= 0) out += "key " + std::to_string(fields->key);
        } else {
            error = "unknown placeholder {" + name + "}";
            return false;
        }
    }
    return true;
}

}  // namespace kb

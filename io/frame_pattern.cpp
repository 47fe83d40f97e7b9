#include "io/frame_pattern.h"

#include "core/error.h"

namespace kb {

namespace {

constexpr int kMaxWidth = 18;  // an int64 frame number has at most 19 digits

}  // namespace

std::string FramePattern::format(int64_t frame) const {
    std::string digits = std::to_string(frame);
    if (int(digits.size()) < width)
        digits.insert(0, size_t(width) - digits.size(), zero_pad ? '0' : ' ');
    return prefix + digits + suffix;
}

std::optional<FramePattern> parse_frame_pattern(const std::string& pattern) {
    FramePattern p;
    bool found = false;
    std::string* out = &p.prefix;
    // '#' is a frame field only in the file name: "take#2/f_%04d.ply" keeps its directory.
    const size_t slash = pattern.rfind('/');
    const size_t name_start = slash == std::string::npos ? 0 : slash + 1;
    for (size_t i = 0; i < pattern.size(); ++i) {
        char c = pattern[i];
        if (c == '#' && i >= name_start) {
            size_t j = i;
            while (j < pattern.size() && pattern[j] == '#') ++j;
            if (found) throw InputError(pattern + ": more than one frame field");
            if (j - i > size_t(kMaxWidth))
                throw InputError(pattern + ": frame field at character " + std::to_string(i + 1) +
                                 " has " + std::to_string(j - i) + " '#', more than " +
                                 std::to_string(kMaxWidth) + " digits");
            found = true;
            p.zero_pad = true;
            p.hashes = true;
            p.width = int(j - i);
            out = &p.suffix;
            i = j - 1;
            continue;
        }
        if (c != '%') {
            out->push_back(c);
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            out->push_back('%');
            ++i;
            continue;
        }
        size_t j = i + 1;
        bool zero = j < pattern.size() && pattern[j] == '0';
        if (zero) ++j;
        int width = 0;
        while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9' && width < 100)
            width = width * 10 + (pattern[j++] - '0');
        if (j >= pattern.size() || pattern[j] != 'd' || width > kMaxWidth)
            throw InputError(pattern + ": bad frame field at character " + std::to_string(i + 1) +
                             " (use %d, %4d or %04d; %% for a literal %)");
        if (found) throw InputError(pattern + ": more than one frame field");
        found = true;
        p.zero_pad = zero;
        p.width = width;
        out = &p.suffix;
        i = j;
    }
    if (!found) return std::nullopt;
    return p;
}

void check_frame_field_fits(const FramePattern& pattern, int64_t last_frame,
                            const std::string& pattern_text) {
    if (pattern.width <= 0) return;  // %d: as many digits as the number has
    const size_t needed = std::to_string(last_frame).size();
    if (needed <= size_t(pattern.width)) return;
    std::string wider;  // the same style, just wide enough
    if (pattern.hashes) {
        wider.assign(needed, '#');
    } else {
        wider = pattern.zero_pad ? "%0" : "%";
        wider += std::to_string(needed);
        wider += 'd';
    }
    throw InputError(pattern_text + ": the frame field has " + std::to_string(pattern.width) +
                     (pattern.width == 1 ? " digit" : " digits") + ", too narrow for frame " +
                     std::to_string(last_frame) + " (use " + wider + " or wider)");
}

}  // namespace kb

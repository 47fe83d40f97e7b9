#include "io/frame_pattern.h"

#include "core/error.h"

namespace kb {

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
    for (size_t i = 0; i < pattern.size(); ++i) {
        char c = pattern[i];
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
        if (j >= pattern.size() || pattern[j] != 'd' || width > 18)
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

}  // namespace kb

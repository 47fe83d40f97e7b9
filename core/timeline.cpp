#include "core/timeline.h"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/quote.h"

namespace kb {

namespace {

// More frames than this is a typo in --fps (or in the times), not a job.
constexpr double kMaxFrames = 1e8;

// Shortest text that reads back as the same double ("0.2", not "0.20000000000000001").
std::string number_text(double value) {
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof(buf), value);
    return std::string(buf, res.ptr);
}

bool is_separator(char c) {
    return c == ',' || c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// A whole number >= 0 made of digits only; false on anything else (signs, spaces, overflow).
bool parse_frame_number(std::string_view text, int64_t& value) {
    if (text.empty()) return false;
    for (char c : text)
        if (c < '0' || c > '9') return false;
    auto res = std::from_chars(text.data(), text.data() + text.size(), value);
    return res.ec == std::errc() && res.ptr == text.data() + text.size();
}

}  // namespace

int64_t Timeline::frame_count() const {
    if (key_times.empty()) return 0;
    return int64_t(std::floor((key_times.back() - key_times.front()) * fps + 1e-9)) + 1;
}

std::vector<double> uniform_key_times(size_t keyframes, double duration) {
    if (keyframes == 0) return {};
    if (keyframes == 1) return {0.0};
    double n = double(keyframes - 1);
    double d = duration > 0 ? duration : 0.2 * n;
    std::vector<double> times(keyframes);
    for (size_t k = 0; k < keyframes; ++k) times[k] = double(k) * d / n;
    times.back() = d;  // exact, whatever the rounding of k * d / n
    return times;
}

Timeline make_timeline(size_t keyframes, double duration, const std::vector<double>& times,
                       double fps, const TimingNames& names) {
    if (keyframes < 1) throw InputError("no keyframes");
    if (!std::isfinite(fps) || fps <= 0)
        throw InputError(names.fps + " must be a finite number greater than 0, got " +
                         number_text(fps));

    Timeline tl;
    tl.fps = fps;
    if (times.empty()) {
        if (!std::isfinite(duration))
            throw InputError(names.duration + " must be a finite number, got " +
                             number_text(duration));
        tl.key_times = keyframes == 1 ? std::vector<double>{0.0}  // one frame, t = 0
                                      : uniform_key_times(keyframes, duration);
    } else {
        if (times.size() != keyframes)
            throw InputError(names.times + " has " + std::to_string(times.size()) + " values for " +
                             std::to_string(keyframes) + " keyframes");
        for (size_t k = 0; k < times.size(); ++k) {
            if (!std::isfinite(times[k]))
                throw InputError(names.times + ": value " + std::to_string(k + 1) +
                                 " is not a finite number (" + number_text(times[k]) + ")");
            if (k > 0 && !(times[k] > times[k - 1]))
                throw InputError(names.times + ": value " + std::to_string(k + 1) + " (" +
                                 number_text(times[k]) + ") is not greater than value " +
                                 std::to_string(k) + " (" + number_text(times[k - 1]) + ")");
        }
        tl.key_times = times;
    }

    double span = tl.key_times.back() - tl.key_times.front();
    double frames = span * fps + 1e-9;  // frame_count() - 1 before the floor
    if (!(frames < kMaxFrames))
        throw InputError(names.fps + " " + number_text(fps) + " over " + number_text(span) +
                         " s of keyframes gives more than 100000000 frames");
    return tl;
}

std::vector<double> parse_times(const std::string& text, const std::string& source) {
    // Positions are lines when the text has several (a --times-file), values otherwise.
    size_t newline = text.find('\n');
    bool multiline = newline != std::string::npos &&
                     text.find_first_not_of(" \t\r\n", newline) != std::string::npos;
    std::vector<double> values;
    size_t line = 1;
    size_t i = 0;
    bool comma_pending = true;  // a value is expected before the next comma
    auto where = [&](size_t value_index) {
        return source + ": " +
               (multiline ? "line " + std::to_string(line)
                          : "value " + std::to_string(value_index)) +
               ": ";
    };
    while (i < text.size()) {
        char c = text[i];
        if (c == '\n') {
            ++line;
            ++i;
            comma_pending = true;
            continue;
        }
        if (c == '#') {  // comment to the end of the line
            while (i < text.size() && text[i] != '\n') ++i;
            continue;
        }
        if (c == ',') {
            if (comma_pending) throw InputError(where(values.size() + 1) + "empty value");
            comma_pending = true;
            ++i;
            continue;
        }
        if (is_separator(c)) {
            ++i;
            continue;
        }
        size_t start = i;
        while (i < text.size() && !is_separator(text[i]) && text[i] != '#') ++i;
        std::string_view token(text.data() + start, i - start);
        std::string_view digits = token;
        if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);
        double value = 0;
        auto res = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        if (res.ec == std::errc::result_out_of_range)
            throw InputError(where(values.size() + 1) + "out of range: " + quoted(token));
        if (res.ec != std::errc() || res.ptr != digits.data() + digits.size())
            throw InputError(where(values.size() + 1) + "not a number: " + quoted(token));
        if (!std::isfinite(value))
            throw InputError(where(values.size() + 1) + "not a finite number: " + quoted(token));
        values.push_back(value);
        comma_pending = false;
    }
    if (values.empty()) throw InputError(source + ": no times given");
    return values;
}

FrameRange parse_frame_range(const std::string& spec, int64_t frame_count,
                             const std::string& name) {
    if (spec.empty()) return {0, frame_count};
    auto fail = [&](const std::string& what) {
        return InputError(name + " " + spec + ": " + what);
    };

    size_t colon = spec.find(':');
    std::string_view a_text, b_text;
    bool single = colon == std::string::npos;
    if (single) {
        a_text = spec;
    } else {
        if (spec.find(':', colon + 1) != std::string::npos) throw fail("expected A:B (one colon)");
        a_text = std::string_view(spec).substr(0, colon);
        b_text = std::string_view(spec).substr(colon + 1);
    }

    int64_t first = 0;
    int64_t last = frame_count;
    if (!a_text.empty() && !parse_frame_number(a_text, first))
        throw fail(quoted(a_text) + " is not a frame number (a whole number >= 0)");
    if (single) {
        if (first == INT64_MAX) throw fail("frame number too large");
        last = first + 1;
    } else if (!b_text.empty() && !parse_frame_number(b_text, last)) {
        throw fail(quoted(b_text) + " is not a frame number (a whole number >= 0)");
    }

    bool end_given = single || !b_text.empty();
    if (end_given && first > last) throw fail("start is after end");
    if (end_given && first == last) throw InputError(name + " " + spec + " selects no frames");
    if (first >= frame_count)
        throw fail("start " + std::to_string(first) + " is not below the frame count " +
                   std::to_string(frame_count) + " (frames are 0 to " +
                   std::to_string(frame_count - 1) + ")");
    if (last > frame_count) last = frame_count;
    return {first, last};
}

}  // namespace kb

#pragma once
// Keyframe times and frame times (docs/schemes.md#time).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace kb {

struct Timeline {
    std::vector<double> key_times;  // strictly increasing, one per keyframe
    double fps = 30;

    // N = floor((t_last - t_0) * fps + 1e-9) + 1
    int64_t frame_count() const;
    // t_f = t_0 + f / fps
    double frame_time(int64_t f) const { return key_times.front() + double(f) / fps; }
};

// Uniform times t_k = k * D / (p - 1); D defaults to 0.2 s * (p - 1) when duration <= 0.
std::vector<double> uniform_key_times(size_t keyframes, double duration);

// The names error messages give the timing values: the caller's own ("--fps" on the command
// line, where cli/options.cpp passes its flags), so core/ knows no flag names.
struct TimingNames {
    std::string fps = "fps", duration = "duration", times = "times";
};

// Builds and validates a timeline. `times` empty -> uniform over `duration` (<= 0 means
// the default). One keyframe is a timeline of one frame (t = 0, or its time); callers that
// interpolate need two. Throws InputError for no keyframes, a wrong count, non-increasing or
// non-finite times, or fps that is not a finite number > 0 (or too large to count frames).
Timeline make_timeline(size_t keyframes, double duration, const std::vector<double>& times,
                       double fps, const TimingNames& names = {});

// Parses "0,0.25,0.4" (commas and/or whitespace). Throws InputError naming `source` (the
// file, or the caller's name for the value).
std::vector<double> parse_times(const std::string& text, const std::string& source);

// Global frame range [first, last) from "A:B" (either side may be empty). B is clipped to
// frame_count; A >= frame_count or A > B is an InputError. Empty spec = all frames.
// Both sides are whole numbers >= 0 (digits only). "A" without a colon is the single
// frame A (= "A:A+1"). An explicitly empty range ("10:10") is an InputError too. Messages
// call the range `name` (the CLI passes "--frames").
struct FrameRange {
    int64_t first = 0;
    int64_t last = 0;  // exclusive
    int64_t count() const { return last - first; }
};
FrameRange parse_frame_range(const std::string& spec, int64_t frame_count,
                             const std::string& name = "frames");

}  // namespace kb

#pragma once
// Output names with a printf-style frame field: "frames/frame_%04d.ply".
#include <cstdint>
#include <optional>
#include <string>

namespace kb {

struct FramePattern {
    std::string prefix, suffix;  // around the field, with "%%" already turned into "%"
    int width = 0;               // minimum digits
    bool zero_pad = false;

    std::string format(int64_t frame) const;
};

// Parses a pattern with exactly one %d, %Nd or %0Nd field (%% is a literal %). Returns
// nullopt when the string has no field; throws InputError for a malformed or second field.
std::optional<FramePattern> parse_frame_pattern(const std::string& pattern);

}  // namespace kb

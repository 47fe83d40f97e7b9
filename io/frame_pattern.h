#pragma once
// Output names with a frame field: printf-style "frames/frame_%04d.ply", or Blender-style
// "frames/frame_####.ply" (as many digits as hashes, zero padded).
#include <cstdint>
#include <optional>
#include <string>

namespace kb {

struct FramePattern {
    std::string prefix, suffix;  // around the field, with "%%" already turned into "%"
    int width = 0;               // minimum digits
    bool zero_pad = false;
    bool hashes = false;  // the field was written as '#'s (then always zero_pad): for messages

    std::string format(int64_t frame) const;
};

// Parses a pattern with exactly one frame field: %d, %Nd (space padded), %0Nd (zero padded)
// or, in the file name (after the last '/'), one run of N '#' (zero padded to N digits, as
// Blender does: "f_####.ply" formats as "f_%04d.ply"). %% is a literal %; '#' in a directory
// name is literal. Widths go up to 18. Returns nullopt when the string has no field; throws
// InputError (message starting with the pattern) for a malformed field or a second one (two
// % fields, two runs of '#', or a % field and '#'s).
std::optional<FramePattern> parse_frame_pattern(const std::string& pattern);

// Throws InputError when `pattern` has a fixed width (%03d, %3d, ###: width > 0) and
// `last_frame` needs more characters than that, e.g. "out/f_%03d.ply: the frame field has 3
// digits, too narrow for frame 1200 (use %04d or wider)". Names wider than the field would
// break a fixed-width sequence (and its byte order), so the run is refused before anything
// is written. Space padding (%3d) counts as fixed width too; %d (width 0) always fits.
// `pattern_text` is the pattern as the user wrote it, for the message.
void check_frame_field_fits(const FramePattern& pattern, int64_t last_frame,
                            const std::string& pattern_text);

}  // namespace kb

#pragma once
// "did you mean …?" for mistyped names (schemes, output types, flags, enumerated values), as
// git and f3d suggest: the closest candidate by edit distance, when it is close enough.
#include <string>
#include <vector>

namespace kb {

// The candidate `value` most likely meant, or "" when none is close: the one with the
// fewest single-character edits (insert, delete, substitute, swap two neighbours; case
// ignored, so "Z" means "z"), if that is at most a third of the longer name (at least 1
// edit allowed), or else the only candidate that starts with `value`.
std::string closest_name(const std::string& value, const std::vector<std::string>& candidates);

// " (did you mean \"X\"?)" for closest_name, or "" when nothing is close.
std::string did_you_mean(const std::string& value, const std::vector<std::string>& candidates);

}  // namespace kb

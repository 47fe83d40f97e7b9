#pragma once
// The files of a frame pattern that are already on disk: what --skip-existing keeps, what
// --no-overwrite refuses, and what an earlier, longer run left behind (--clean).
#include <cstdint>
#include <map>
#include <string>

#include "io/frame_pattern.h"

namespace kb {

// frame number -> path, for every regular file in the pattern's directory whose name is
// pattern.format(n) for some n >= 0 (so "f_0012.ply" matches f_%04d.ply, "f_12.ply" and
// ".f_0012.ply.tmp" do not). Empty when the directory does not exist.
std::map<int64_t, std::string> existing_frame_files(const FramePattern& pattern);

}  // namespace kb

#pragma once
// Turns POSE... arguments into keyframe files, and loads them into a PoseSet.
#include <string>
#include <vector>

#include "core/pose_set.h"

namespace kb {

class ThreadPool;

// "pose_2" < "pose_10": digit runs compare by value, everything else byte by byte.
bool natural_less(const std::string& a, const std::string& b);

// True for the extensions keybake reads (.ply .off .obj .stl .om, any case).
bool is_pose_file(const std::string& path);

// Each argument is a file (kept as is), a directory (its pose files in natural order, not
// recursive) or @list.txt (one path per line; blank lines and '#' comments skipped;
// relative paths are relative to the list's directory). Order is the order given.
// Throws InputError for a missing file, an empty directory or an unreadable list.
std::vector<std::string> expand_inputs(const std::vector<std::string>& args);

// Reads every pose (several at a time on the pool) and checks they share vertices and faces.
// Warnings (colours in some poses only) are appended to `warnings`.
PoseSet load_poses(const std::vector<std::string>& paths, ThreadPool& pool,
                   std::vector<std::string>& warnings);

}  // namespace kb

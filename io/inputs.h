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

// What expand_inputs picks from a directory, and what it never takes.
struct InputOptions {
    // The one pose type read from directories: "ply", ".ply", ".PLY" (any case, dot or
    // not). Empty: a directory must hold a single pose type. Files named on the command line
    // or in a list are not filtered by it.
    std::string ext;
    // What this run writes: output paths ("anim.glb", "anim.ply") and frame patterns
    // ("frames/frame_%04d.ply", "frames/frame_####.ply"). A file that is one of them (see
    // is_output_of) is never an input, wherever it comes from: directory, list or command line.
    std::vector<std::string> exclude;
};

// Each argument is a file (kept as is), a directory (its pose files in natural order, not
// recursive; names starting with '.' skipped) or @list.txt (one path per line; blank lines and
// '#' comments skipped; relative paths are relative to the list's directory). Order is the
// order given. Files that are outputs of this run (options.exclude) are skipped silently.
// Throws InputError for a missing file, an unreadable list, a bad options.ext, a directory
// holding several pose types when options.ext is empty ("DIR: holds pose files of several
// types (12 .ply, 11 .off): keep one type per directory or pick one with --ext ply"), a
// directory with no pose files left (of options.ext, once hidden files and outputs are
// skipped), or when every input given is an output of this run.
std::vector<std::string> expand_inputs(const std::vector<std::string>& args,
                                       const InputOptions& options = {});

// True when `path` is a file that `output` names: `output` is a path or a frame pattern
// (io/frame_pattern.h: "%04d" or "####"). Both sides are compared after
// std::filesystem::weakly_canonical (so "out/./a.ply", "out/x/../a.ply" and a symlink to it
// are the same file; neither needs to exist). A pattern matches a file whose name the
// pattern formats for some frame number >= 0: "f/frame_%04d.ply" matches f/frame_0007.ply and
// f/frame_12345.ply, not f/frame_7.ply (that name is never written). An output that parses
// as a pattern also matches its own literal name; one that does not parse ("100%.glb") is
// compared as a plain path. Never throws.
bool is_output_of(const std::string& path, const std::string& output);

// Reads every pose (several at a time on the pool) and checks they share vertices and faces.
// Warnings (colours in some poses only) are appended to `warnings`.
PoseSet load_poses(const std::vector<std::string>& paths, ThreadPool& pool,
                   std::vector<std::string>& warnings);

// The same checks, without holding the keyframes: a streamed set (core/pose_set.h) that holds
// pose 0 and reads every other keyframe from its file when the bake loop's window needs it.
// Before returning, every other pose is checked against pose 0 on the pool (one file per
// thread), keeping none of its data: a binary PLY whose header is pose 0's byte for byte is
// read only for its face section (after the vertex records, found by seeking) and the
// texture coordinate fields of its vertex records, which must equal pose 0's byte for byte;
// an ASCII PLY whose header is pose 0's has its vertex lines scanned (each value a plain
// number that io/ply_reader.cpp reads, its texture coordinates pose 0's text) and the rest,
// from the first face line on, compared with pose 0's bytes; any other pose (another
// format, another header, other bytes) is read whole and compared as load_poses compares it. A
// difference is the InputError load_poses gives for the first such pose in order, before anything
// is written.
PoseSet load_poses_streamed(const std::vector<std::string>& paths, ThreadPool& pool,
                            std::vector<std::string>& warnings);
// The same, for a bake that never reads the poses marked in `unread` (a slice's into blended
// frames). A text pose among them that has pose 0's header needs only vertex lines its
// reader takes as vertex records (the declared number of tokens each, pose 0's texture
// coordinate text), whatever their values, and pose 0's bytes from the first face on, as a
// binary PLY's values are not looked at: its topology is what is checked.
// With `defer`, when pose 0 is a binary PLY or a text pose and they are in its folder, they are
// compared with pose 0's bytes (as above) while the bake runs instead (the set's
// later_check), as if they matched; a sink
// commits nothing until that check says so (FrameSink::holds_commits). When a pose checked
// now differs, the poses are loaded again, every one checked now and whole, so that the error
// is the first differing pose's.
PoseSet load_slice_poses(const std::vector<std::string>& paths, ThreadPool& pool,
                         std::vector<std::string>& warnings, const std::vector<bool>& unread,
                         bool defer);

// A PLY's TextureFile (pose 0's, `first`) and material textures resolved against its
// directory, as load_poses does: materials compare across poses as resolved paths.
void resolve_textures(Mesh& mesh, const std::string& path, bool first);

}  // namespace kb

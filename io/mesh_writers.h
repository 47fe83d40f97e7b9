#pragma once
// File sinks: one mesh per frame (PLY, OFF, OBJ) and the PC2 point cache.
#include <memory>
#include <optional>
#include <string>

#include "core/frame_sink.h"
#include "io/frame_pattern.h"

namespace kb {

enum class MeshFormat { ply, off, obj };

// The format for a file name by its extension (.ply .off .obj, any case), or nullopt.
std::optional<MeshFormat> mesh_format_for(const std::string& path);

// Writes frame f to pattern->format(f), or, without a pattern, the run's one frame to `path`
// (a second frame is an InputError: plan_bake refuses such runs first). Same polygons as the
// input, colours as uchar RGBA when the poses have them. PLY is binary little-endian unless
// `ascii`; OFF and OBJ are text formats.
std::unique_ptr<FrameSink> make_frame_mesh_writer(const std::optional<FramePattern>& pattern,
                                                  const std::string& path, MeshFormat format,
                                                  bool ascii);

// PC2 point cache at `path` (header "POINTCACHE2\0", version 1, vertex count, start frame,
// sampling 1, frame count, then float32 xyz per vertex per frame, little endian), streamed,
// plus the rest mesh (keyframe 0) beside it as a binary PLY with the same stem.
std::unique_ptr<FrameSink> make_pc2_writer(const std::string& path);

// The rest mesh file written beside a PC2 cache ("anim.pc2" -> "anim.ply").
std::string pc2_rest_mesh_path(const std::string& pc2_path);

}  // namespace kb

#pragma once
// Document stage of the glTF writer: the JSON of a planned layout (io/gltf_layout.h): asset,
// scene, node, mesh with its morph targets and their names, material, animation, accessors,
// buffer views and buffers, in that order, written with io/gltf_json's Json.
#include <cstddef>
#include <string>

#include "core/pose_set.h"
#include "io/gltf_layout.h"
#include "io/gltf_writer.h"

namespace kb {

// The glTF JSON of `layout` for the file `path`: the node and mesh are named after its stem,
// a .gltf's buffer is its gltf_buffer_path, the morph targets after their poses.
std::string gltf_document(const gltf::Layout& layout, const PoseSet& poses, const std::string& path,
                          const GltfOptions& options);

// Pose k as messages and target names call it: its input path, else "pose k".
std::string gltf_pose_name(const PoseSet& poses, size_t k);

}  // namespace kb

#pragma once
// Writes a mesh as Blender 3.x's PLY exporter lays it out: binary little-endian, float x y z,
// float nx ny nz (area-weighted vertex normals), uchar red green blue alpha when the mesh
// has colours, then `list uchar uint vertex_indices` faces. What a user exports poses as;
// the shipped sample, the benchmarks and the tests use it.
#include <string>

#include "core/mesh.h"

namespace kb {

// Throws std::runtime_error naming the path (cannot open, write failed, a face over 255
// corners).
void write_blender_ply(const std::string& path, const kb::Mesh& mesh);

}  // namespace kb

#pragma once
// Area-weighted vertex normals, shared by the glTF writer and the renderer.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace kb {

// For every vertex, the sum of the unnormalised face normals (b - a) x (c - a) of the
// triangles using it (length = twice the triangle's area, so big faces count more),
// normalised. A vertex with no triangle, or whose sum is zero, gets (0, 0, 1).
// Deterministic: one pass in triangle order, the same result on every run and thread count.
//   positions  #V by 3
//   triangles  #T by 3 vertex indices, each < vertex_count
//   normals    #V by 3, written
void vertex_normals(const float* positions, size_t vertex_count, const uint32_t* triangles,
                    size_t triangle_count, float* normals);

// The same, returning #V by 3 normals; `triangles` holds 3 indices per triangle.
std::vector<float> vertex_normals(const float* positions, size_t vertex_count,
                                  const std::vector<uint32_t>& triangles);

}  // namespace kb

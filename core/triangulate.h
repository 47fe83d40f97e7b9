#pragma once
// Polygon faces -> triangles, for glTF output and rendering. Computed once from one pose
// (keyframe 0) and reused for every frame, so every frame has the same triangles.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace kb {

// Triangulates the CSR faces (as in Mesh: face f is face_indices[face_offsets[f] ..
// face_offsets[f+1])) of a mesh whose positions are #V by 3 floats. The offsets may be a run
// of a larger mesh's (they index the whole face_indices): its faces' triangles, in order.
//
// * Triangles pass through; a strictly convex polygon becomes a fan from its first vertex.
// * Any other polygon is projected onto its best-fit plane (Newell normal) and ear-clipped,
//   preferring ears with a positive angle and no other vertex inside. When no such ear is
//   left (collinear, self-intersecting or coincident points) the most convex remaining
//   corner is clipped anyway, so the loop always ends after n - 3 clips: O(n^2) per n-gon.
// * Every n-gon gives n - 2 triangles with the polygon's winding, except that triangles
//   naming one vertex twice (degenerate in every pose) are dropped. Zero-area triangles
//   with three distinct vertices are kept: they may open up in other poses.
// * Faces with fewer than 3 vertices give nothing.
//
// Returns 3 indices per triangle. Throws InputError for an index >= vertex_count.
std::vector<uint32_t> triangulate(const float* positions, size_t vertex_count,
                                  std::span<const uint32_t> face_offsets,
                                  std::span<const uint32_t> face_indices);

}  // namespace kb

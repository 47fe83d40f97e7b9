#pragma once
// The keyframes of one bake: every pose's positions (and colours), one shared face list.
#include <cstddef>
#include <string>
#include <vector>

#include "core/key_arrays.h"
#include "core/mesh.h"

namespace kb {

struct PoseSet {
    std::vector<std::string> names;  // one per keyframe (the input paths)
    KeyArrays positions;             // one #V by 3 array per keyframe, in one block
    // Colours: one #V by 4 array per keyframe when every pose has them (blended), one array
    // (pose 0's, used for every frame) when only some do, or none.
    KeyArrays colors;
    std::vector<uint32_t> face_offsets;  // shared faces, CSR as in Mesh
    std::vector<uint32_t> face_indices;
    // Texture coordinates, static like the faces: pose 0's (#V by 2, v up as in the files),
    // which every pose must carry too; empty when the poses have none.
    std::vector<float> uvs;
    // Per-corner texture coordinates of pose 0 until split_corner_uvs turns them into
    // per-vertex ones (then empty).
    std::vector<float> corner_uvs;
    // After split_corner_uvs: for each vertex added by the split, the input vertex it copies
    // (vertex m + i, m the vertex count of the files, copies vertex split_sources[i]).
    std::vector<uint32_t> split_sources;
    // The texture file: the one pose 0 names (resolved against its directory by
    // load_poses), or --texture; "" for none.
    std::string texture;
    std::vector<float> base_color;  // pose 0's material colour, RGBA; empty for none
    // Several materials, static like the faces (every pose must have the same): as in Mesh,
    // two or more and one index per face, or both empty (one material: texture, base_color).
    std::vector<Material> materials;
    std::vector<uint32_t> face_materials;

    size_t keyframe_count() const { return positions.size(); }
    size_t vertex_count() const { return positions.length() / 3; }
    size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
    bool has_colors() const { return !colors.empty(); }
    bool blends_colors() const { return colors.size() > 1; }
    bool has_uvs() const { return !uvs.empty(); }
    bool has_materials() const { return !materials.empty(); }
    // The colours keyframe k is drawn with: its own when colours blend, else pose 0's, or
    // null when the poses have none.
    const float* key_colors(size_t k) const {
        return blends_colors() ? colors[k].data() : has_colors() ? colors[0].data() : nullptr;
    }
    // The colours of a blended frame: `blended` (#V by 4) when colours blend, else as above.
    const float* frame_colors(const float* blended) const {
        return blends_colors() ? blended : key_colors(0);
    }
};

// Adds `mesh` as the next keyframe. The first pose defines vertex count, faces and texture
// coordinates; a later pose that differs throws InputError naming `name`, the first pose and
// how they differ ("vertex count 5124 vs 5120", "face 17 differs", "texture coordinates of
// vertex 12 (0.25, 0.5) differ from (0.25, 0.75)" beyond 1e-6, "no texture coordinates"). Returns a
// warning to print (or "") when colours are present in some poses but not all (the set falls back
// to pose 0's).
std::string add_pose(PoseSet& set, Mesh&& mesh, const std::string& name);

// Per-corner texture coordinates -> per-vertex ones, as glTF and the mesh formats need:
// corners of one vertex that carry different UVs get a vertex each. The first corner of a
// vertex (in face order) keeps it; each other distinct UV of that vertex adds one vertex at
// the end, which copies the original's position (in every pose) and colour, so it moves
// exactly as its original. The split depends only on pose 0's faces and corner UVs, which
// every pose shares, so it is the same for every pose. A vertex no corner uses gets (0, 0).
// No-op without corner UVs.
void split_corner_uvs(PoseSet& set);

}  // namespace kb

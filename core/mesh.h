#pragma once
// A pose mesh: positions, optional vertex colours, polygon faces. Vertex order and
// count are exactly those of the file; faces are kept as the polygons they were.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace kb {

// One material of a mesh with several (OBJ usemtl groups, PLY texnumber): its name, base
// colour and opacity (RGBA; empty: none given) and base colour texture file ("" for none).
struct Material {
    std::string name;
    std::vector<float> base_color;
    std::string texture;
    bool operator==(const Material&) const = default;
};

struct Mesh {
    std::vector<float> positions;  // #V by 3, xyz interleaved
    std::vector<float> colors;     // #V by 4, RGBA in [0,1]; empty when the file has none
    // #V by 2 texture coordinates as the file has them (u right, v up: origin bottom left);
    // empty when the file has none.
    std::vector<float> uvs;
    // 2 texture coordinates per face corner, in face_indices order (MeshLab's per-face
    // "texcoord"); empty when the file has none. load_poses splits the vertices whose
    // corners disagree (core/pose_set.h: split_corner_uvs).
    std::vector<float> corner_uvs;
    std::string texture;  // the texture file the mesh names (PLY TextureFile, MTL map_Kd), or ""
    // The material's base colour and opacity (OBJ: MTL Kd and d / 1 - Tr); empty for none.
    std::vector<float> base_color;
    // Several materials: two or more (in the file's order, only those a face uses) and each
    // face's index into them (face_count() entries). Both empty when the faces share one
    // material, which `texture` and `base_color` describe. With several, `texture` and
    // `base_color` are those of face 0's material.
    std::vector<Material> materials;
    std::vector<uint32_t> face_materials;
    // Polygon faces in CSR form: face f has vertices face_indices[face_offsets[f] ..
    // face_offsets[f+1]). face_offsets has face_count()+1 entries (or is empty: no faces).
    std::vector<uint32_t> face_offsets;
    std::vector<uint32_t> face_indices;
    // What the reader read past and the user should hear of (a header line taken as a
    // comment, a material library it could not read), each naming the file: the commands
    // print them as warnings (not with -q) and list them in --json "warnings".
    std::vector<std::string> warnings;

    size_t vertex_count() const { return positions.size() / 3; }
    size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
    bool has_colors() const { return !colors.empty(); }
    bool has_uvs() const { return !uvs.empty(); }
    bool has_materials() const { return !materials.empty(); }
};

// Axis-aligned bounds of positions; {0,0,0},{0,0,0} for an empty mesh.
struct Bounds {
    float min[3] = {0, 0, 0};
    float max[3] = {0, 0, 0};
    double diagonal() const;
};
Bounds mesh_bounds(const float* positions, size_t vertex_count);

// Describes the first difference between the face lists of a and b ("face count 12 vs
// 10", "face 17 differs"), or returns an empty string when they are identical.
std::string face_difference(const Mesh& a, const Mesh& b);

// Keeps only the materials some face uses, renumbering face_materials in the list's order;
// with fewer than two left, clears both lists and sets texture and base_color to the one
// material's. A mesh reader calls it after reading the faces.
void compact_materials(Mesh& mesh);

}  // namespace kb

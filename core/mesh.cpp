#include "core/mesh.h"

#include <algorithm>
#include <cmath>

namespace kb {

double Bounds::diagonal() const {
    double s = 0;
    for (int c = 0; c < 3; ++c) s += double(max[c] - min[c]) * double(max[c] - min[c]);
    return std::sqrt(s);
}

Bounds mesh_bounds(const float* positions, size_t vertex_count) {
    Bounds b;
    if (vertex_count == 0) return b;
    for (int c = 0; c < 3; ++c) b.min[c] = b.max[c] = positions[c];
    for (size_t v = 1; v < vertex_count; ++v)
        for (int c = 0; c < 3; ++c) {
            b.min[c] = std::min(b.min[c], positions[3 * v + c]);
            b.max[c] = std::max(b.max[c], positions[3 * v + c]);
        }
    return b;
}

std::string face_difference(const Mesh& a, const Mesh& b) {
    if (a.face_count() != b.face_count())
        return "face count " + std::to_string(b.face_count()) + " vs " +
               std::to_string(a.face_count());
    for (size_t f = 0; f < a.face_count(); ++f) {
        uint32_t a0 = a.face_offsets[f], a1 = a.face_offsets[f + 1];
        uint32_t b0 = b.face_offsets[f], b1 = b.face_offsets[f + 1];
        if (a1 - a0 != b1 - b0 ||
            !std::equal(a.face_indices.begin() + a0, a.face_indices.begin() + a1,
                        b.face_indices.begin() + b0))
            return "face " + std::to_string(f) + " differs";
    }
    return {};
}

void compact_materials(Mesh& mesh) {
    if (mesh.materials.empty()) return;
    std::vector<uint32_t> renumber(mesh.materials.size(), UINT32_MAX);
    for (uint32_t m : mesh.face_materials) renumber[m] = 0;
    std::vector<Material> used;
    for (size_t m = 0; m < mesh.materials.size(); ++m)
        if (renumber[m] == 0) {
            renumber[m] = uint32_t(used.size());
            used.push_back(std::move(mesh.materials[m]));
        }
    for (uint32_t& m : mesh.face_materials) m = renumber[m];
    if (used.size() >= 2) {
        const Material& first = used[mesh.face_materials.front()];
        mesh.texture = first.texture;
        mesh.base_color = first.base_color;
        mesh.materials = std::move(used);
        return;
    }
    if (used.size() == 1) {
        mesh.texture = used[0].texture;
        mesh.base_color = used[0].base_color;
    }
    mesh.materials.clear();
    mesh.face_materials.clear();
}

}  // namespace kb

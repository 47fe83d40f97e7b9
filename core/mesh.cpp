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

}  // namespace kb

#include "core/normals.h"

#include <algorithm>
#include <cmath>

namespace kb {

void vertex_normals(const float* positions, size_t vertex_count, const uint32_t* triangles,
                    size_t triangle_count, float* normals) {
    std::fill(normals, normals + 3 * vertex_count, 0.0f);
    for (size_t t = 0; t < triangle_count; ++t) {
        const uint32_t* tri = triangles + 3 * t;
        const float* a = positions + 3 * size_t(tri[0]);
        const float* b = positions + 3 * size_t(tri[1]);
        const float* c = positions + 3 * size_t(tri[2]);
        float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; ++k) {
            float* out = normals + 3 * size_t(tri[k]);
            out[0] += n[0];
            out[1] += n[1];
            out[2] += n[2];
        }
    }
    for (size_t v = 0; v < vertex_count; ++v) {
        float* n = normals + 3 * v;
        double x = n[0], y = n[1], z = n[2];
        double len = std::sqrt(x * x + y * y + z * z);
        if (len > 0 && std::isfinite(len)) {
            n[0] = float(x / len);
            n[1] = float(y / len);
            n[2] = float(z / len);
        } else {
            n[0] = 0, n[1] = 0, n[2] = 1;
        }
    }
}

std::vector<float> vertex_normals(const float* positions, size_t vertex_count,
                                  const std::vector<uint32_t>& triangles) {
    std::vector<float> normals(3 * vertex_count);
    vertex_normals(positions, vertex_count, triangles.data(), triangles.size() / 3, normals.data());
    return normals;
}

}  // namespace kb

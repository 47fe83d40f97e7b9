#include "core/normals.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/triangulate.h"

namespace kb {
namespace {

double length(const float* n) {
    return std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
}

TEST(VertexNormals, CubeCornersPointOutward) {
    // Unit cube around the origin, quads wound counter-clockwise seen from outside.
    std::vector<float> pos;
    for (int i = 0; i < 8; ++i)
        pos.insert(pos.end(), {i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f});
    std::vector<uint32_t> offsets = {0, 4, 8, 12, 16, 20, 24};
    std::vector<uint32_t> quads = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4,
                                   2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    std::vector<uint32_t> tris = triangulate(pos.data(), 8, offsets, quads);
    std::vector<float> n = vertex_normals(pos.data(), 8, tris);
    for (int v = 0; v < 8; ++v) {
        // Each corner touches one or two triangles of each of its three faces, so the
        // normal leans toward faces split through it but always points outward.
        double d = 0;
        for (int c = 0; c < 3; ++c) d += n[3 * v + c] * pos[3 * v + c];
        EXPECT_GT(d / (length(&n[3 * v]) * length(&pos[3 * v])), 0.75) << "corner " << v;
        EXPECT_NEAR(length(&n[3 * v]), 1.0, 1e-6);
        for (int c = 0; c < 3; ++c) EXPECT_GT(n[3 * v + c] * pos[3 * v + c], 0);
    }
}

TEST(VertexNormals, SphereNormalsAreRadial) {
    const int rings = 40, segments = 80;
    std::vector<float> pos;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s < segments; ++s) {
            double th = std::numbers::pi * r / rings, ph = 2 * std::numbers::pi * s / segments;
            pos.insert(pos.end(), {float(std::sin(th) * std::cos(ph)),
                                   float(std::sin(th) * std::sin(ph)), float(std::cos(th))});
        }
    std::vector<uint32_t> offsets = {0}, faces;
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            uint32_t a = r * segments + s, b = r * segments + (s + 1) % segments;
            faces.insert(faces.end(), {a, a + segments, b + segments, b});  // outward
            offsets.push_back(uint32_t(faces.size()));
        }
    size_t m = pos.size() / 3;
    std::vector<uint32_t> tris = triangulate(pos.data(), m, offsets, faces);
    std::vector<float> n = vertex_normals(pos.data(), m, tris);
    for (size_t v = segments; v < m - segments; ++v) {  // poles are many coincident points
        double d =
            n[3 * v] * pos[3 * v] + n[3 * v + 1] * pos[3 * v + 1] + n[3 * v + 2] * pos[3 * v + 2];
        ASSERT_GT(d, 0.999) << "vertex " << v;
    }
}

TEST(VertexNormals, WeightedByArea) {
    // Vertex 0 is shared by a big triangle in the xy plane (area 2, normal +z) and a small
    // one in the xz plane (area 0.5, wound to give +y).
    std::vector<float> pos = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 1, 1, 0, 0};
    std::vector<uint32_t> tris = {0, 1, 2, 0, 3, 4};
    std::vector<float> n = vertex_normals(pos.data(), 5, tris);
    // (b - a) x (c - a): big = (0, 0, 4), small = (0,0,1) x (1,0,0) = (0, 1, 0).
    double want[3] = {0, 1 / std::sqrt(17.0), 4 / std::sqrt(17.0)};
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[c], want[c], 1e-7);
    // Vertex 2 only sees the big triangle.
    EXPECT_FLOAT_EQ(n[8], 1.0f);
}

TEST(VertexNormals, IsolatedAndDegenerateVerticesGetAFallback) {
    std::vector<float> pos = {0, 0, 0, 1, 0, 0, 2, 0, 0, 5, 5, 5};
    std::vector<uint32_t> tris = {0, 1, 2};  // collinear: zero area
    std::vector<float> n = vertex_normals(pos.data(), 4, tris);
    for (int v = 0; v < 4; ++v) {
        EXPECT_EQ(n[3 * v], 0.0f);
        EXPECT_EQ(n[3 * v + 1], 0.0f);
        EXPECT_EQ(n[3 * v + 2], 1.0f);
    }
}

TEST(VertexNormals, DeterministicAndFastOnABigGrid) {
    const uint32_t w = 480;  // 230k vertices
    std::vector<float> pos;
    for (uint32_t y = 0; y < w; ++y)
        for (uint32_t x = 0; x < w; ++x)
            pos.insert(pos.end(),
                       {float(x), float(y), float(std::sin(0.1 * x) * std::cos(0.07 * y))});
    std::vector<uint32_t> tris;
    for (uint32_t y = 0; y + 1 < w; ++y)
        for (uint32_t x = 0; x + 1 < w; ++x) {
            uint32_t a = y * w + x;
            tris.insert(tris.end(), {a, a + 1, a + w + 1, a, a + w + 1, a + w});
        }
    auto start = std::chrono::steady_clock::now();
    std::vector<float> a = vertex_normals(pos.data(), w * w, tris);
    double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::vector<float> b = vertex_normals(pos.data(), w * w, tris);
    EXPECT_EQ(a, b);
    EXPECT_LT(seconds, 1.0);  // a few ms in practice; generous for loaded CI machines
    for (size_t v = 0; v < size_t(w) * w; ++v) ASSERT_GT(a[3 * v + 2], 0.0f);
}

}  // namespace
}  // namespace kb

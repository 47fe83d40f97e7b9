#include "samples/figure/figure.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

namespace kb::test {
namespace {

using Motion = FigureOptions::Motion;

FigureOptions figure(size_t vertices, int keyframes = 11, Motion motion = Motion::wave) {
    FigureOptions o;
    o.target_vertices = vertices;
    o.keyframes = keyframes;
    o.motion = motion;
    return o;
}

double distance(const Mesh& a, const Mesh& b, size_t v) {
    double s = 0;
    for (int c = 0; c < 3; ++c) {
        double d = double(a.positions[3 * v + c]) - b.positions[3 * v + c];
        s += d * d;
    }
    return std::sqrt(s);
}

// Divergence theorem over fan-triangulated faces: positive when faces wind outward.
double signed_volume(const Mesh& m) {
    double volume = 0;
    auto p = [&](uint32_t i) { return &m.positions[3 * size_t(m.face_indices[i])]; };
    for (size_t f = 0; f < m.face_count(); ++f)
        for (uint32_t i = m.face_offsets[f] + 1; i + 1 < m.face_offsets[f + 1]; ++i) {
            const float *a = p(m.face_offsets[f]), *b = p(i), *c = p(i + 1);
            volume += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
                       double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
                       double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
                      6;
        }
    return volume;
}

TEST(Figure, VertexCountIsNearTheTarget) {
    for (size_t target : {300, 1500, 20000, 200000}) {
        std::vector<Mesh> poses = make_figure_poses(figure(target, 2));
        double n = double(poses[0].vertex_count());
        EXPECT_GE(n, 0.85 * double(target)) << target;
        EXPECT_LE(n, 1.15 * double(target)) << target;
    }
}

TEST(Figure, PosesShareVertexCountAndFaces) {
    std::vector<Mesh> poses = make_figure_poses(figure(1500));
    ASSERT_EQ(poses.size(), 11u);
    for (const Mesh& m : poses) {
        EXPECT_EQ(m.vertex_count(), poses[0].vertex_count());
        EXPECT_EQ(m.colors.size(), 4 * m.vertex_count());
        EXPECT_EQ(face_difference(poses[0], m), "");
    }
}

TEST(Figure, FacesHaveDistinctInRangeIndicesAndNoDuplicates) {
    for (size_t target : {300, 1500}) {
        Mesh m = make_figure_poses(figure(target, 1))[0];
        ASSERT_GT(m.face_count(), 0u);
        EXPECT_EQ(m.face_offsets.front(), 0u);
        EXPECT_EQ(m.face_offsets.back(), m.face_indices.size());
        std::set<std::vector<uint32_t>> seen;
        size_t triangles = 0, quads = 0;
        for (size_t f = 0; f < m.face_count(); ++f) {
            std::vector<uint32_t> face(m.face_indices.begin() + m.face_offsets[f],
                                       m.face_indices.begin() + m.face_offsets[f + 1]);
            ASSERT_GE(face.size(), 3u) << "face " << f;
            for (uint32_t i : face) ASSERT_LT(i, m.vertex_count()) << "face " << f;
            std::sort(face.begin(), face.end());
            ASSERT_EQ(std::adjacent_find(face.begin(), face.end()), face.end()) << "face " << f;
            EXPECT_TRUE(seen.insert(face).second) << "duplicate face " << f;
            triangles += face.size() == 3, quads += face.size() == 4;
        }
        EXPECT_GT(triangles, 0u);  // caps
        EXPECT_GT(quads, triangles);
    }
}

TEST(Figure, RestPoseStandsOnTheGroundFacingPlusZ) {
    Mesh m = make_figure_poses(figure(1500, 1))[0];
    Bounds b = mesh_bounds(m.positions.data(), m.vertex_count());
    EXPECT_NEAR(b.min[1], 0.0, 1e-6);
    EXPECT_NEAR(b.max[1], 1.8, 0.05);
    EXPECT_NEAR(b.min[0], -b.max[0], 0.01);  // symmetric about x = 0
    EXPECT_GT(b.max[2], 0.15);               // toes forward
    EXPECT_LT(b.min[2], -0.05);
    EXPECT_GT(signed_volume(m), 0.03);  // outward winding (parts overlap, so more than a body)
    for (float c : m.colors) {
        EXPECT_GE(c, 0.0f);
        EXPECT_LE(c, 1.0f);
    }
}

TEST(Figure, WaveRaisesTheRightHandAndKeepsTheFeetDown) {
    std::vector<Mesh> poses = make_figure_poses(figure(1500));
    const Mesh& rest = poses[0];
    size_t hand = 0;  // the right fingertips: the vertex furthest to -X at rest
    for (size_t v = 0; v < rest.vertex_count(); ++v)
        if (rest.positions[3 * v] < rest.positions[3 * hand]) hand = v;
    double moved = 0, highest = 0;
    for (const Mesh& m : poses) {
        moved = std::max(moved, distance(rest, m, hand));
        highest = std::max(highest, double(m.positions[3 * hand + 1]));
    }
    EXPECT_GT(moved, 0.5);    // over a quarter of the height
    EXPECT_GT(highest, 1.6);  // above the shoulders
    for (size_t k = 1; k + 1 < poses.size(); ++k) {
        EXPECT_GT(distance(poses[k - 1], poses[k], hand), 0.02) << "pose " << k;
        for (size_t v = 0; v < rest.vertex_count(); ++v) {
            if (rest.positions[3 * v + 1] > 0.03f) continue;  // soles
            EXPECT_NEAR(poses[k].positions[3 * v + 1], rest.positions[3 * v + 1], 0.01);
            EXPECT_LT(distance(rest, poses[k], v), 0.03);
        }
    }
    EXPECT_LT(distance(rest, poses.back(), hand), 1e-5);  // back at rest: cyclic
}

TEST(Figure, WalkSwingsTheLegsAndLoops) {
    std::vector<Mesh> poses = make_figure_poses(figure(1500, 9, Motion::walk));
    const Mesh& first = poses[0];
    double max_move = 0;
    for (size_t v = 0; v < first.vertex_count(); ++v) {
        EXPECT_LT(distance(first, poses.back(), v), 1e-4);
        max_move = std::max(max_move, distance(first, poses[4], v));
    }
    EXPECT_GT(max_move, 0.3);  // half a cycle later the feet have swapped
    EXPECT_EQ(face_difference(first, poses[4]), "");
}

TEST(Figure, ZUpRotatesAboutX) {
    FigureOptions o = figure(1500, 3);
    std::vector<Mesh> y_up = make_figure_poses(o);
    o.z_up = true;
    std::vector<Mesh> z_up = make_figure_poses(o);
    for (size_t k = 0; k < y_up.size(); ++k)
        for (size_t v = 0; v < y_up[k].vertex_count(); ++v) {
            const float* a = &y_up[k].positions[3 * v];
            const float* b = &z_up[k].positions[3 * v];
            ASSERT_NEAR(b[0], a[0], 1e-5);
            ASSERT_NEAR(b[1], -a[2], 1e-5);
            ASSERT_NEAR(b[2], a[1], 1e-5);
        }
}

TEST(Figure, IsDeterministicAndColorsAreOptional) {
    std::vector<Mesh> a = make_figure_poses(figure(1500));
    std::vector<Mesh> b = make_figure_poses(figure(1500));
    for (size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].positions, b[k].positions);
        EXPECT_EQ(a[k].colors, b[k].colors);
        EXPECT_EQ(a[k].face_indices, b[k].face_indices);
    }
    FigureOptions o = figure(1500, 2);
    o.colors = false;
    std::vector<Mesh> plain = make_figure_poses(o);
    EXPECT_FALSE(plain[0].has_colors());
    EXPECT_EQ(plain[1].positions, a[10].positions);  // colours do not move vertices
    EXPECT_THROW(make_figure_poses(figure(1500, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace kb::test

// The pose set: texture coordinates are static like the faces, so every pose must carry pose
// 0's (within 1e-6), and the first one that does not is named with its vertex.
#include "core/pose_set.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace kb {
namespace {

Mesh quad(float z, std::vector<float> uvs, std::string texture = {}) {
    Mesh m;
    m.positions = {0, 0, z, 1, 0, z, 1, 1, z, 0, 1, z};
    m.face_offsets = {0, 4};
    m.face_indices = {0, 1, 2, 3};
    m.uvs = std::move(uvs);
    m.texture = std::move(texture);
    return m;
}

std::string error_of(PoseSet& set, Mesh m, const std::string& name) {
    try {
        add_pose(set, std::move(m), name);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(PoseSet, TextureCoordinatesAreStaticLikeTheFaces) {
    const std::vector<float> uv = {0, 0, 1, 0, 1, 1, 0, 1};
    PoseSet set;
    add_pose(set, quad(0, uv, "skin.png"), "a.ply");
    add_pose(set, quad(1, {0, 0, 1, 0, 1, 1, 0, 1.0000005f}), "b.ply");  // within 1e-6
    EXPECT_EQ(set.uvs, uv);
    EXPECT_EQ(set.texture, "skin.png");
    EXPECT_EQ(set.keyframe_count(), 2u);

    EXPECT_EQ(error_of(set, quad(2, {0, 0, 1, 0, 1, 0.75f, 0, 1}), "c.ply"),
              "c.ply: texture coordinates of vertex 2 (1, 0.75) differ from (1, 1) in a.ply (all "
              "poses must share them)");
    EXPECT_EQ(error_of(set, quad(2, {}), "d.ply"),
              "d.ply: no texture coordinates, a.ply has them (all poses must share them, as they "
              "share faces)");
    PoseSet plain;
    add_pose(plain, quad(0, {}), "a.ply");
    EXPECT_EQ(error_of(plain, quad(1, uv), "e.ply"),
              "e.ply: has texture coordinates, a.ply has none (all poses must share them, as "
              "they share faces)");
}

// Two triangles of a quad whose shared edge is a UV seam: its two vertices split, the split
// copies move with their originals in every pose, the faces use them, every corner keeps its
// UV; the same split for every pose.
TEST(PoseSet, PerCornerTextureCoordinatesSplitAtSeams) {
    PoseSet set;
    for (int k = 0; k < 2; ++k) {
        Mesh m;
        m.positions = {0, 0, float(k), 1, 0, 0, 1, 1, 0, 0, 1, 0, 5, 5, 5};  // vertex 4: unused
        m.colors.assign(20, 0.5f);
        m.colors[4 * 2] = 1.0f;
        m.face_offsets = {0, 3, 6};
        m.face_indices = {0, 1, 2, 0, 2, 3};
        // Corners 0 and 2 (vertex 0, 2) of face 0 differ from corners 3 and 4 of face 1.
        m.corner_uvs = {0, 0, 0.5f, 0, 0.5f, 0.5f, 0.6f, 0, 0.9f, 0.5f, 0.6f, 0.5f};
        add_pose(set, std::move(m), "k" + std::to_string(k));
    }
    split_corner_uvs(set);
    ASSERT_EQ(set.vertex_count(), 7u);
    EXPECT_EQ(set.split_sources, (std::vector<uint32_t>{0, 2}));
    EXPECT_EQ(set.face_indices, (std::vector<uint32_t>{0, 1, 2, 5, 6, 3}));
    EXPECT_TRUE(set.corner_uvs.empty());
    const std::vector<float> corner_uvs = {0,    0, 0.5f, 0,    0.5f, 0.5f,
                                           0.6f, 0, 0.9f, 0.5f, 0.6f, 0.5f};
    for (size_t c = 0; c < 6; ++c) {
        uint32_t v = set.face_indices[c];
        EXPECT_EQ(set.uvs[2 * v], corner_uvs[2 * c]) << c;
        EXPECT_EQ(set.uvs[2 * v + 1], corner_uvs[2 * c + 1]) << c;
    }
    EXPECT_EQ(set.uvs[8], 0.0f);  // vertex 4, in no face
    for (size_t k = 0; k < 2; ++k) {
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(set.positions[k][3 * 5 + a], set.positions[k][3 * 0 + a]);
            EXPECT_EQ(set.positions[k][3 * 6 + a], set.positions[k][3 * 2 + a]);
        }
        EXPECT_EQ(set.colors[k][4 * 6], 1.0f);  // vertex 2's colour
    }
    EXPECT_EQ(set.positions[1][3 * 5 + 2], 1.0f);  // moves as vertex 0 does
}

TEST(PoseSet, PerCornerTextureCoordinatesMustAgreeAcrossPoses) {
    PoseSet set;
    Mesh a;
    a.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    a.face_offsets = {0, 3};
    a.face_indices = {0, 1, 2};
    a.corner_uvs = {0, 0, 1, 0, 0, 1};
    Mesh b = a;
    b.corner_uvs[3] = 0.5f;
    add_pose(set, std::move(a), "a.ply");
    EXPECT_EQ(error_of(set, std::move(b), "b.ply"),
              "b.ply: texture coordinates of face corner 1 (1, 0.5) differ from (1, 0) in a.ply "
              "(all poses must share them)");
}

}  // namespace
}  // namespace kb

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

}  // namespace
}  // namespace kb

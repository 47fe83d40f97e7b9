// The GL path in-process: a context, edges for the wireframe, pixels of simple scenes.
#include "render/mesh_renderer.h"

#include <gtest/gtest.h>

#include "render/gl_context.h"
#include "render/gl_thread.h"

namespace kb {
namespace {

TEST(PolygonEdges, SharedEdgesOnceRepeatedCornersDropped) {
    // A quad and a triangle sharing edge 1-2, and a degenerate face naming 3 twice.
    std::vector<uint32_t> offsets = {0, 4, 7, 10}, indices = {0, 1, 2, 3, 2, 1, 4, 3, 3, 0};
    std::vector<uint32_t> edges = polygon_edges(offsets, indices);
    std::vector<uint32_t> expected = {0, 1, 0, 3, 1, 2, 1, 4, 2, 3, 2, 4};
    EXPECT_EQ(edges, expected);
}

TEST(GlContext, OffersCoreProfile33WithMultisampling) {
    GlThread gl;
    EXPECT_TRUE(gl.context().core_profile());
    int major = 0, minor = 0;
    std::sscanf(gl.context().version().c_str(), "%d.%d", &major, &minor);
    EXPECT_GE(major * 10 + minor, 33);
    EXPECT_GE(gl.context().max_samples(), 4);
    EXPECT_FALSE(gl.context().renderer().empty());
}

PoseSet square_poses(bool colors) {
    Mesh m;
    m.positions = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    m.face_offsets = {0, 4};
    m.face_indices = {0, 1, 2, 3};
    if (colors) m.colors = {1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 1};
    PoseSet set;
    add_pose(set, Mesh(m), "a");
    add_pose(set, std::move(m), "b");
    return set;
}

TEST(MeshRenderer, DrawsAFramedLitSquareWithItsColours) {
    PoseSet poses = square_poses(true);
    RenderMesh mesh = prepare_render_mesh(poses);
    ASSERT_EQ(mesh.triangles.size(), 6u);
    ASSERT_EQ(mesh.edges.size(), 8u);
    GlThread gl;
    MeshRenderer renderer(gl, mesh, 64, 48, 4);
    EXPECT_EQ(renderer.samples(), 4);
    ViewSettings view;
    view.elevation_deg = 0;
    Framing framing =
        frame_bounds(mesh_bounds(poses.positions[0].data(), 4), view, 64.0 / 48, false);
    DrawStyle style;
    style.transparent = true;
    Image image;
    renderer.render(poses.positions[0].data(), poses.colors[0].data(), camera_for(framing, view, 0),
                    style, image);
    ASSERT_EQ(image.width, 64);
    ASSERT_EQ(image.height, 48);
    // Rows come back top first: the top is blue (y = +1), the bottom red (y = -1).
    const uint8_t* top = image.at(32, 6);
    const uint8_t* bottom = image.at(32, 41);
    EXPECT_EQ(top[3], 255);
    EXPECT_EQ(bottom[3], 255);
    EXPECT_GT(top[2], 2 * top[0]);
    EXPECT_GT(bottom[0], 2 * bottom[2]);
    EXPECT_EQ(image.at(1, 24)[3], 0);  // the margin beside the square is clear
    // Lit: the square faces the camera, so it is far brighter than the ambient alone.
    EXPECT_GT(int(bottom[0]), 150);

    // Clay when there are no colours, drawn back to front just the same (two-sided).
    Image clay;
    ViewSettings back = view;
    back.azimuth_deg = 180;
    renderer.render(poses.positions[0].data(), nullptr, camera_for(framing, back, 0), style, clay);
    const uint8_t* c = clay.at(32, 24);
    EXPECT_EQ(c[3], 255);
    EXPECT_GT(int(c[0]), 120);
    EXPECT_LT(std::abs(int(c[0]) - int(c[2])), 40);
}

}  // namespace
}  // namespace kb

// The GL path in-process: a context, edges for the wireframe, pixels of simple scenes.
#include "render/mesh_renderer.h"

#include <gtest/gtest.h>

#include "render/gl_context.h"
#include "render/gl_thread.h"
#include "samples/figure/figure.h"
#include "tests/render/image_check.h"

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

// A unit cube, 12 triangles wound counter-clockwise seen from outside.
std::vector<float> cube_positions() {
    return {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
}
std::vector<uint32_t> cube_triangles() {
    return {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
            1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
}

size_t count_true(const std::vector<bool>& v) {
    return size_t(std::count(v.begin(), v.end(), true));
}

TEST(ClosedOutwardTriangles, ClosedOutwardCubeOnly) {
    std::vector<float> p = cube_positions();
    std::vector<uint32_t> t = cube_triangles();
    EXPECT_EQ(count_true(closed_outward_triangles(p.data(), 8, t)), 12u);

    std::vector<uint32_t> inverted = t;  // inside out: negative volume
    for (size_t i = 0; i < inverted.size(); i += 3) std::swap(inverted[i + 1], inverted[i + 2]);
    EXPECT_EQ(count_true(closed_outward_triangles(p.data(), 8, inverted)), 0u);

    std::vector<uint32_t> open(t.begin(), t.end() - 6);  // one side missing
    EXPECT_EQ(count_true(closed_outward_triangles(p.data(), 8, open)), 0u);

    std::vector<uint32_t> flipped = t;  // one triangle wound the wrong way
    std::swap(flipped[1], flipped[2]);
    EXPECT_EQ(count_true(closed_outward_triangles(p.data(), 8, flipped)), 0u);

    std::vector<uint32_t> doubled = t;  // a triangle twice: its edges are no longer manifold
    doubled.insert(doubled.end(), t.begin(), t.begin() + 3);
    EXPECT_EQ(count_true(closed_outward_triangles(p.data(), 8, doubled)), 0u);

    std::vector<uint32_t> degenerate = t;  // a sliver naming one corner twice
    degenerate.insert(degenerate.end(), {0, 0, 1});
    EXPECT_EQ(count_true(closed_outward_triangles(p.data(), 8, degenerate)), 0u);
}

TEST(ClosedOutwardTriangles, PartsAreJudgedApart) {
    // The cube and, not connected to it, an open square: only the cube is closed.
    std::vector<float> p = cube_positions();
    p.insert(p.end(), {3, 0, 0, 4, 0, 0, 4, 1, 0, 3, 1, 0});
    std::vector<uint32_t> t = {8, 9, 10, 8, 10, 11};
    std::vector<uint32_t> cube = cube_triangles();
    t.insert(t.end(), cube.begin(), cube.end());
    std::vector<bool> closed = closed_outward_triangles(p.data(), 12, t);
    EXPECT_FALSE(closed[0]);
    EXPECT_FALSE(closed[1]);
    EXPECT_EQ(count_true(closed), 12u);

    // prepare_render_mesh puts the closed part first, each group in its own order.
    Mesh m;
    m.positions = p;
    m.face_offsets = {0, 4};
    m.face_indices = {8, 9, 10, 11};
    for (size_t i = 0; i < cube.size(); i += 3) {
        m.face_indices.insert(m.face_indices.end(), &cube[i], &cube[i] + 3);
        m.face_offsets.push_back(uint32_t(m.face_indices.size()));
    }
    PoseSet poses;
    add_pose(poses, Mesh(m), "a");
    add_pose(poses, std::move(m), "b");
    RenderMesh culled = prepare_render_mesh(poses);
    EXPECT_EQ(culled.closed_triangles, 12u);
    EXPECT_EQ(std::vector<uint32_t>(culled.triangles.begin(), culled.triangles.begin() + 36), cube);
    RenderMesh two_sided = prepare_render_mesh(poses, false);
    EXPECT_EQ(two_sided.closed_triangles, 0u);
    EXPECT_EQ(std::vector<uint32_t>(two_sided.triangles.begin(), two_sided.triangles.begin() + 6),
              std::vector<uint32_t>({8, 9, 10, 8, 10, 11}));
}

TEST(MeshRenderer, CullingClosedPartsLeavesTheImageAsItWas) {
    // The figure is made of closed tubes: culled, it must look exactly as drawn two-sided,
    // from the front, the side and above.
    FigureOptions options;
    options.keyframes = 3;
    options.target_vertices = 4000;
    PoseSet poses;
    for (Mesh& m : make_figure_poses(options)) add_pose(poses, std::move(m), "pose");
    RenderMesh culled = prepare_render_mesh(poses);
    RenderMesh two_sided = prepare_render_mesh(poses, false);
    ASSERT_EQ(culled.closed_triangles, culled.triangles.size() / 3);  // every tube is closed
    GlThread gl;
    MeshRenderer a(gl, culled, 160, 120, 4), b(gl, two_sided, 160, 120, 4);
    Framing framing = frame_bounds(mesh_bounds(poses.positions[1].data(), poses.vertex_count()),
                                   ViewSettings{}, 160.0 / 120, false);
    DrawStyle style;
    for (double azimuth : {0.0, 90.0, 215.0}) {
        ViewSettings view;
        view.azimuth_deg = azimuth;
        view.elevation_deg = azimuth > 200 ? 60 : 10;
        Image x, y;
        Camera camera = camera_for(framing, view, 0);
        a.render(poses.positions[1].data(), poses.colors[1].data(), camera, style, x);
        b.render(poses.positions[1].data(), poses.colors[1].data(), camera, style, y);
        test::ImageDifference d = test::compare_images(x, y);
        ASSERT_TRUE(d.same_size);
        EXPECT_LT(d.over_fraction, 0.0005) << "azimuth " << azimuth;
        EXPECT_LT(d.mean, 0.1) << "azimuth " << azimuth;
    }
}

}  // namespace
}  // namespace kb

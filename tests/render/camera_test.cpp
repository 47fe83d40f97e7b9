// Framing: every point of the framed volume lands inside the image with the margin, tightly,
// centred, for boxes, views and turntable orbits.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace kb {
namespace {

struct Projected {
    double x, y, depth;
};

Projected project(const Camera& c, const Vec3& p) {
    double v[4] = {0, 0, 0, 0}, clip[4] = {0, 0, 0, 0};
    for (int r = 0; r < 4; ++r)
        v[r] = c.view[0 * 4 + r] * p[0] + c.view[1 * 4 + r] * p[1] + c.view[2 * 4 + r] * p[2] +
               c.view[3 * 4 + r];
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) clip[r] += c.projection[k * 4 + r] * v[k];
    return {clip[0] / clip[3], clip[1] / clip[3], clip[2] / clip[3]};
}

Bounds box(float x0, float y0, float z0, float x1, float y1, float z1) {
    Bounds b;
    b.min[0] = x0, b.min[1] = y0, b.min[2] = z0;
    b.max[0] = x1, b.max[1] = y1, b.max[2] = z1;
    return b;
}

// Largest |x| and |y| over the box corners, and the centre of their extent.
void extent(const Camera& c, const Bounds& b, double& max_x, double& max_y, double& mid_x,
            double& mid_y, double& min_depth, double& max_depth) {
    double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
    min_depth = 1e9, max_depth = -1e9;
    for (int k = 0; k < 8; ++k) {
        Vec3 p{k & 1 ? b.max[0] : b.min[0], k & 2 ? b.max[1] : b.min[1],
               k & 4 ? b.max[2] : b.min[2]};
        Projected q = project(c, p);
        lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x);
        lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
        min_depth = std::min(min_depth, q.depth), max_depth = std::max(max_depth, q.depth);
    }
    max_x = std::max(-lo_x, hi_x), max_y = std::max(-lo_y, hi_y);
    mid_x = 0.5 * (lo_x + hi_x), mid_y = 0.5 * (lo_y + hi_y);
}

TEST(Camera, FramesTheBoxTightlyAndCentred) {
    const Bounds boxes[] = {box(-0.3f, 0, -0.15f, 0.3f, 1.8f, 0.15f),  // a standing figure
                            box(-2, -1, -0.5f, 2, 1, 0.5f), box(10, 10, 10, 11, 10.2f, 13)};
    for (const Bounds& b : boxes)
        for (double az : {0.0, 30.0, 135.0, -90.0})
            for (double el : {0.0, 10.0, 45.0, -30.0})
                for (bool z_up : {false, true}) {
                    ViewSettings v;
                    v.azimuth_deg = az;
                    v.elevation_deg = el;
                    v.z_up = z_up;
                    Framing f = frame_bounds(b, v, 16.0 / 9, false);
                    Camera c = camera_for(f, v, 0);
                    double mx, my, cx, cy, d0, d1;
                    extent(c, b, mx, my, cx, cy, d0, d1);
                    const double limit = 1 - v.margin;
                    EXPECT_LE(mx, limit + 1e-6);
                    EXPECT_LE(my, limit + 1e-6);
                    EXPECT_NEAR(std::max(mx, my), limit, 1e-4) << "not as close as it can be";
                    EXPECT_NEAR(cx, 0, 1e-4);
                    EXPECT_NEAR(cy, 0, 1e-4);
                    EXPECT_GT(d0, -1);  // inside the depth range: not clipped
                    EXPECT_LT(d1, 1);
                }
}

TEST(Camera, TurntableFramingHoldsAllTheWayRound) {
    Bounds b = box(-0.9f, 0, -0.2f, 0.3f, 1.8f, 0.4f);  // an arm stretched out to one side
    ViewSettings v;
    v.elevation_deg = 20;
    Framing f = frame_bounds(b, v, 4.0 / 3, true);
    for (int i = 0; i <= 36; ++i) {
        Camera c = camera_for(f, v, 10.0 * i);
        double mx, my, cx, cy, d0, d1;
        extent(c, b, mx, my, cx, cy, d0, d1);
        EXPECT_LE(mx, 1 - v.margin + 1e-6) << i;
        EXPECT_LE(my, 1 - v.margin + 1e-6) << i;
        EXPECT_GT(d0, -1);
        EXPECT_LT(d1, 1);
    }
    // A full turn is the same camera.
    Camera a = camera_for(f, v, 0), z = camera_for(f, v, 360);
    for (int k = 0; k < 16; ++k) EXPECT_NEAR(a.view[k], z.view[k], 1e-5);
}

TEST(Camera, AzimuthTurnsCounterClockwiseSeenFromAbove) {
    Bounds b = box(-1, -1, -1, 1, 1, 1);
    for (bool z_up : {false, true}) {
        ViewSettings v;
        v.elevation_deg = 0;
        v.z_up = z_up;
        Framing f = frame_bounds(b, v, 1, false);
        Camera front = camera_for(f, v, 0), side = camera_for(f, v, 90);
        // Front: +Z for Y-up, -Y for Z-up (Blender's front view). 90 degrees on: +X.
        EXPECT_GT(z_up ? -front.eye[1] : front.eye[2], 1);
        EXPECT_GT(side.eye[0], 1);
        EXPECT_NEAR(front.up[1], 1, 1e-9);  // world up is view up at zero elevation
    }
}

TEST(Camera, DistanceOverrideIsKept) {
    ViewSettings v;
    v.distance = 25;
    Framing f = frame_bounds(box(0, 0, 0, 1, 2, 1), v, 1, false);
    EXPECT_DOUBLE_EQ(f.distance, 25);
    EXPECT_LT(f.near_plane, 25 - 1);
    EXPECT_GT(f.far_plane, 25 + 1);
}

}  // namespace
}  // namespace kb

#include "core/triangulate.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace kb {
namespace {

struct Polygon {
    std::vector<float> positions;  // #V by 3
    std::vector<uint32_t> offsets{0}, indices;
};

// Adds one face through the given 2D points in the z = 0 plane (or a tilted plane).
Polygon polygon_2d(const std::vector<std::array<double, 2>>& pts, bool tilted = false) {
    Polygon p;
    for (auto [x, y] : pts) {
        if (tilted)  // rotated about x by 30 degrees and moved away from the origin
            p.positions.insert(p.positions.end(), {float(x + 100), float(y * std::cos(0.5236) + 50),
                                                   float(y * std::sin(0.5236) - 20)});
        else
            p.positions.insert(p.positions.end(), {float(x), float(y), 0.0f});
        p.indices.push_back(uint32_t(p.indices.size()));
    }
    p.offsets.push_back(uint32_t(p.indices.size()));
    return p;
}

std::vector<uint32_t> run(const Polygon& p) {
    return triangulate(p.positions.data(), p.positions.size() / 3, p.offsets, p.indices);
}

// The triangle's area vector ((b - a) x (c - a)) / 2, in double.
std::array<double, 3> area_vector(const Polygon& p, const uint32_t* t) {
    const float* a = &p.positions[3 * t[0]];
    const float* b = &p.positions[3 * t[1]];
    const float* c = &p.positions[3 * t[2]];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) e1[k] = double(b[k]) - a[k], e2[k] = double(c[k]) - a[k];
    return {0.5 * (e1[1] * e2[2] - e1[2] * e2[1]), 0.5 * (e1[2] * e2[0] - e1[0] * e2[2]),
            0.5 * (e1[0] * e2[1] - e1[1] * e2[0])};
}

double shoelace(const std::vector<std::array<double, 2>>& pts) {
    double a = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        auto [x0, y0] = pts[i];
        auto [x1, y1] = pts[(i + 1) % pts.size()];
        a += x0 * y1 - x1 * y0;
    }
    return 0.5 * a;
}

// A proper triangulation of a simple polygon: n - 2 triangles, each wound like the polygon
// (area vector along its normal), areas adding up to the polygon's.
void expect_proper(const std::vector<std::array<double, 2>>& pts, bool tilted = false) {
    Polygon p = polygon_2d(pts, tilted);
    std::vector<uint32_t> tris = run(p);
    ASSERT_EQ(tris.size(), 3 * (pts.size() - 2));
    double want = shoelace(pts);
    // The plane's normal: +z, or +z rotated about x by 30 degrees.
    double n[3] = {0, tilted ? -std::sin(0.5236) : 0.0, tilted ? std::cos(0.5236) : 1.0};
    double sum = 0;
    for (size_t t = 0; t < tris.size(); t += 3) {
        auto a = area_vector(p, &tris[t]);
        double along = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
        EXPECT_GT(along * (want > 0 ? 1 : -1), 1e-9 * std::fabs(want)) << "triangle " << t / 3;
        sum += along;
    }
    EXPECT_NEAR(sum, want, 1e-4 * std::fabs(want));
}

TEST(Triangulate, TrianglesPassThrough) {
    Polygon p = polygon_2d({{0, 0}, {1, 0}, {0, 1}});
    EXPECT_EQ(run(p), (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Triangulate, ConvexQuadIsAFanFromTheFirstVertex) {
    Polygon p = polygon_2d({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    EXPECT_EQ(run(p), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    expect_proper({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
}

TEST(Triangulate, ConvexNGonsKeepAreaAndWinding) {
    for (int n : {5, 6, 12, 64}) {
        std::vector<std::array<double, 2>> pts;
        for (int i = 0; i < n; ++i) {
            double a = 2 * std::numbers::pi * i / n;
            pts.push_back({3 * std::cos(a), 2 * std::sin(a)});
        }
        expect_proper(pts);
        expect_proper(pts, true);
        std::reverse(pts.begin(), pts.end());  // clockwise: triangles stay clockwise
        expect_proper(pts);
    }
}

TEST(Triangulate, ConcaveLShape) {
    std::vector<std::array<double, 2>> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    expect_proper(l);
    expect_proper(l, true);
    // The reflex corner first: a fan from it would still be right, from others it is not.
    std::rotate(l.begin(), l.begin() + 3, l.end());
    expect_proper(l);
    std::reverse(l.begin(), l.end());
    expect_proper(l);
}

TEST(Triangulate, ConcaveQuadDart) {
    expect_proper({{0, 0}, {2, 1}, {0, 2}, {0.5, 1}});
    expect_proper({{0.5, 1}, {0, 0}, {2, 1}, {0, 2}});
}

TEST(Triangulate, Star) {
    std::vector<std::array<double, 2>> star;
    for (int i = 0; i < 10; ++i) {
        double a = 2 * std::numbers::pi * i / 10, r = i % 2 ? 0.4 : 1.0;
        star.push_back({r * std::cos(a), r * std::sin(a)});
    }
    expect_proper(star);
    expect_proper(star, true);
}

// A quad whose corner at position `straight` turns by sin ~ 2 h (the others by 90 degrees or
// so), its coordinates exact in float: (0, 0) (1, -h) (2, 0) (1, 1) in the plane of axes i
// and j, scaled by 2^e, at `offset` along the third axis, the order rotated.
Polygon near_straight_quad(double h, size_t straight, int i, int j, int e, float offset) {
    const double base[4][2] = {{0, 0}, {1, -h}, {2, 0}, {1, 1}};
    Polygon p;
    for (size_t v = 0; v < 4; ++v) {
        const double* q = base[(v + 5 - straight) % 4];
        float xyz[3] = {offset, offset, offset};
        xyz[i] = float(std::ldexp(q[0], e));
        xyz[j] = float(std::ldexp(q[1], e));
        p.positions.insert(p.positions.end(), xyz, xyz + 3);
        p.indices.push_back(uint32_t(v));
    }
    p.offsets.push_back(4);
    return p;
}

// A quad's corner that turns by more than the straightness threshold (sin 1e-9) keeps it a
// convex quad, a fan from its first vertex, whichever plane it lies in, at any scale; one that
// turns by less is straight, and the quad is cut at the other diagonal. The shortcut that
// spares most quads their projection must agree on both sides (sin 2^-29 and 2^-30).
TEST(Triangulate, AQuadIsConvexByTheSameThresholdInAnyPlane) {
    const std::vector<uint32_t> fan = {0, 1, 2, 0, 2, 3}, other = {3, 0, 1, 3, 1, 2};
    for (size_t straight = 0; straight < 4; ++straight) {
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                if (i == j) continue;
                for (int e : {-20, -3, 0, 7, 20}) {
                    for (float offset : {0.0f, 1000.0f}) {
                        SCOPED_TRACE(testing::Message()
                                     << "corner " << straight << " axes " << i << j << " scale 2^"
                                     << e << " offset " << offset);
                        const float o = std::ldexp(offset, e);
                        EXPECT_EQ(
                            run(near_straight_quad(std::ldexp(1.0, -30), straight, i, j, e, o)),
                            fan);
                        if (straight != 0) {  // from vertex 0 ear clipping gives the fan
                            EXPECT_EQ(
                                run(near_straight_quad(std::ldexp(1.0, -31), straight, i, j, e, o)),
                                other);
                        }
                    }
                }
            }
        }
    }
}

// Two vertices near the origin, the edge between them 2^-70 of the others: projected
// relative to vertex 0 in double, the corners at that edge lose it (the shortcut must not
// call the quad convex where the projection does not).
TEST(Triangulate, AQuadWithAnEdgeFarShorterThanTheOthersIsCutAsProjected) {
    Polygon p;
    p.positions = {2.90612137e-21f, -1.99926242e-21f, -2.69274088e-21f, -0.600222886f,
                   0.0902263671f,   -0.194670424f,    -0.717472076f,    0.573198318f,
                   0.880343139f,    1.79337139e-21f,  -8.21391888e-23f, -1.06443069e-21f};
    p.indices = {0, 1, 2, 3};
    p.offsets.push_back(4);
    EXPECT_EQ(run(p), (std::vector<uint32_t>{3, 0, 1, 3, 1, 2}));
}

TEST(Triangulate, CollinearPointsOnEdgesGiveNoSlivers) {
    // A square with extra points on its edges: convex but not strictly; every triangle
    // should still have area.
    expect_proper({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}});
    expect_proper({{1, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}});  // starting on an edge
}

TEST(Triangulate, DegenerateInputTerminatesWithNMinus2Triangles) {
    // All points on one line: nothing to clip cleanly, every triangle has zero area.
    Polygon line = polygon_2d({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}});
    EXPECT_EQ(run(line).size(), 9u);
    // All points equal.
    Polygon dot = polygon_2d({{1, 1}, {1, 1}, {1, 1}, {1, 1}});
    EXPECT_EQ(run(dot).size(), 6u);
    // Self-intersecting: a bow tie and a pentagram (turns left everywhere, twice around).
    EXPECT_EQ(run(polygon_2d({{0, 0}, {1, 1}, {1, 0}, {0, 1}})).size(), 6u);
    std::vector<std::array<double, 2>> pentagram;
    for (int i = 0; i < 5; ++i) {
        double a = 2 * std::numbers::pi * (2 * i) / 5;
        pentagram.push_back({std::cos(a), std::sin(a)});
    }
    EXPECT_EQ(run(polygon_2d(pentagram)).size(), 9u);
}

TEST(Triangulate, RepeatedIndicesAreDropped) {
    Polygon p;
    p.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    p.offsets = {0, 3, 8, 10};
    p.indices = {0, 0, 1,        // a triangle naming 0 twice
                 0, 1, 1, 2, 3,  // a pentagon with a repeated vertex: a quad
                 2, 3};          // a 2-gon: nothing
    std::vector<uint32_t> tris = run(p);
    EXPECT_EQ(tris.size(), 6u);
    for (size_t t = 0; t < tris.size(); t += 3) {
        EXPECT_NE(tris[t], tris[t + 1]);
        EXPECT_NE(tris[t + 1], tris[t + 2]);
        EXPECT_NE(tris[t], tris[t + 2]);
    }
}

TEST(Triangulate, BigConcavePolygonIsFast) {
    std::vector<std::array<double, 2>> gear;
    for (int i = 0; i < 2000; ++i) {
        double a = 2 * std::numbers::pi * i / 2000, r = i % 2 ? 0.9 : 1.0;
        gear.push_back({r * std::cos(a), r * std::sin(a)});
    }
    auto start = std::chrono::steady_clock::now();
    expect_proper(gear);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(Triangulate, MixedMeshKeepsFaceOrder) {
    Polygon p;
    p.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0};
    p.offsets = {0, 4, 7};
    p.indices = {0, 1, 2, 3, 1, 4, 2};
    EXPECT_EQ(run(p), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
}

TEST(Triangulate, IndexOutOfRangeIsAnInputError) {
    Polygon p = polygon_2d({{0, 0}, {1, 0}, {0, 1}});
    p.indices[2] = 7;
    EXPECT_THROW(run(p), InputError);
}

TEST(Triangulate, NoFaces) {
    std::vector<float> pos = {0, 0, 0};
    EXPECT_TRUE(triangulate(pos.data(), 1, {}, {}).empty());
}

}  // namespace
}  // namespace kb

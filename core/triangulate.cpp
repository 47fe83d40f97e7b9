#include "core/triangulate.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"

namespace kb {

namespace {

struct P2 {
    double x, y;
};

double cross(P2 a, P2 b, P2 c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// sin(angle) below which a corner counts as straight: float input projected in double.
constexpr double kStraight = 1e-9;

// The turn at b seen from a to c, relative to the edge lengths: > 0 left (convex for a
// counter-clockwise polygon), ~0 straight, < 0 reflex.
double turn(P2 a, P2 b, P2 c) {
    double e1 = std::hypot(b.x - a.x, b.y - a.y), e2 = std::hypot(c.x - b.x, c.y - b.y);
    if (e1 == 0 || e2 == 0) return 0;
    return cross(a, b, c) / (e1 * e2);
}

// turn(a, b, c) > kStraight, without the square roots: the cross product against the
// product of the squared edge lengths (float input projected in double neither overflows nor
// underflows in these squares).
bool turns_left(P2 a, P2 b, P2 c) {
    double cr = cross(a, b, c);
    if (!(cr > 0)) return false;
    double e1 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
    double e2 = (c.x - b.x) * (c.x - b.x) + (c.y - b.y) * (c.y - b.y);
    return cr * cr > kStraight * kStraight * e1 * e2;
}

// Inside or on the boundary of the counter-clockwise triangle abc.
bool in_triangle(P2 a, P2 b, P2 c, P2 p) {
    return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

bool same(P2 a, P2 b) {
    return a.x == b.x && a.y == b.y;
}

// Projects polygon idx[0, n) onto the plane of its Newell normal, into out[0, n), with a
// basis (u, v) such that u x v is the normal: the polygon's own winding becomes
// counter-clockwise in 2D. Inlined, so that the quads' call is unrolled.
[[gnu::always_inline]] inline void project(const float* positions, const uint32_t* idx, size_t n,
                                           P2* out) {
    double nx = 0, ny = 0, nz = 0;
    for (size_t i = 0; i < n; ++i) {
        const float* a = positions + 3 * size_t(idx[i]);
        const float* b = positions + 3 * size_t(idx[i + 1 < n ? i + 1 : 0]);
        nx += (double(a[1]) - b[1]) * (double(a[2]) + b[2]);
        ny += (double(a[2]) - b[2]) * (double(a[0]) + b[0]);
        nz += (double(a[0]) - b[0]) * (double(a[1]) + b[1]);
    }
    double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len > 0) {
        nx /= len, ny /= len, nz /= len;
    } else {
        nx = 0, ny = 0, nz = 1;  // no area at all: any plane will do
    }
    // u: perpendicular to n, built from the axis n is least aligned with.
    double ax = 0, ay = 0, az = 0;
    if (std::fabs(nx) <= std::fabs(ny) && std::fabs(nx) <= std::fabs(nz))
        ax = 1;
    else if (std::fabs(ny) <= std::fabs(nz))
        ay = 1;
    else
        az = 1;
    double ux = ay * nz - az * ny, uy = az * nx - ax * nz, uz = ax * ny - ay * nx;
    double ul = std::sqrt(ux * ux + uy * uy + uz * uz);
    ux /= ul, uy /= ul, uz /= ul;
    double vx = ny * uz - nz * uy, vy = nz * ux - nx * uz, vz = nx * uy - ny * ux;
    // Relative to the first vertex, so far-from-origin polygons keep their precision.
    const float* o = positions + 3 * size_t(idx[0]);
    for (size_t i = 0; i < n; ++i) {
        const float* p = positions + 3 * size_t(idx[i]);
        double dx = double(p[0]) - o[0], dy = double(p[1]) - o[1], dz = double(p[2]) - o[2];
        out[i] = {dx * ux + dy * uy + dz * uz, dx * vx + dy * vy + dz * vz};
    }
}

// Every corner of pts[0, n) turns left by more than kStraight and the turns add up to one
// full turn (a pentagram turns left everywhere too, but twice around). For a quad, left
// turns everywhere are enough: its four turns, each in (0, pi), add up to a multiple of
// 2 pi below 4 pi, so to one full turn.
[[gnu::always_inline]] inline bool is_strictly_convex(const P2* pts, size_t n) {
    double total = 0;
    for (size_t i = 0; i < n; ++i) {
        P2 a = pts[i > 0 ? i - 1 : n - 1], b = pts[i], c = pts[i + 1 < n ? i + 1 : 0];
        if (!turns_left(a, b, c)) return false;
        if (n == 4) continue;
        double ex = b.x - a.x, ey = b.y - a.y, fx = c.x - b.x, fy = c.y - b.y;
        total += std::atan2(ex * fy - ey * fx, ex * fx + ey * fy);
    }
    return n == 4 || std::fabs(total - 2 * std::numbers::pi) < 1e-6;
}

// A quad that is_strictly_convex would call strictly convex, told without projecting it: at
// every corner the turn against the quad's Newell normal N (for a quad, the cross product of
// its diagonals), (e_in x e_out) . N, exceeds kClearly |e_in| |e_out| |N|, in squares (no
// square root, no division). The projection onto N's plane keeps that dot product and
// shortens the edges, so the projected turn is at least as sharp: with kClearly 1000 times
// kStraight the verdict holds through either computation's rounding. The diagonals must be
// well apart, so that N's direction is well defined, and no edge may be much shorter than
// the quad: the projection's differences round away an edge under about 2^-53 of its
// neighbours (a corner there looks straight to it). False says nothing: project and
// is_strictly_convex decide, as for any polygon. Anything not finite (huge or tiny
// coordinates over- or underflowing the squares) compares false.
constexpr double kClearly = 1e-6;
constexpr double kApart = 1e-3;     // sin of the angle between the diagonals, at least
constexpr double kShortest = 1e-8;  // an edge's length over the longest edge or diagonal

[[gnu::always_inline]] inline bool clearly_convex_quad(const float* positions,
                                                       const uint32_t* idx) {
    double p[4][3];
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) p[i][k] = positions[3 * size_t(idx[i]) + k];
    double d02[3], d13[3], e[4][3];
    for (int k = 0; k < 3; ++k) {
        d02[k] = p[2][k] - p[0][k], d13[k] = p[3][k] - p[1][k];
        for (int i = 0; i < 4; ++i) e[i][k] = p[(i + 1) & 3][k] - p[i][k];  // edge i: i -> i+1
    }
    auto dot = [](const double* a, const double* b) {
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    };
    auto cross = [](const double* a, const double* b, double* out) {
        out[0] = a[1] * b[2] - a[2] * b[1];
        out[1] = a[2] * b[0] - a[0] * b[2];
        out[2] = a[0] * b[1] - a[1] * b[0];
    };
    double n[3];
    cross(d02, d13, n);
    const double nn = dot(n, n);
    if (!(nn > kApart * kApart * dot(d02, d02) * dot(d13, d13))) return false;
    double ee[4];
    for (int i = 0; i < 4; ++i) ee[i] = dot(e[i], e[i]);
    const double longest = std::max({ee[0], ee[1], ee[2], ee[3], dot(d02, d02), dot(d13, d13)});
    bool convex = true;
    for (int i = 0; i < 4; ++i) convex = convex && ee[i] > kShortest * kShortest * longest;
    for (int i = 0; i < 4; ++i) {  // the corner at vertex i + 1: edge i in, edge i + 1 out
        double c[3];
        cross(e[i], e[(i + 1) & 3], c);
        const double s = dot(c, n);
        convex = convex && s > 0 && s * s > kClearly * kClearly * ee[i] * ee[(i + 1) & 3] * nn;
    }
    return convex;
}

class PolygonTriangulator {
public:
    PolygonTriangulator(const float* positions, std::vector<uint32_t>& out)
        : positions_(positions), out_(out) {}

    void run(const uint32_t* idx, size_t n) {
        pts_.resize(n);
        project(positions_, idx, n, pts_.data());
        if (is_strictly_convex(pts_.data(), n))
            for (size_t i = 1; i + 1 < n; ++i) emit(idx[0], idx[i], idx[i + 1]);
        else
            clip_ears(idx, n);
    }

private:
    bool is_ear(size_t a, size_t b, size_t c) const {
        if (!turns_left(pts_[a], pts_[b], pts_[c])) return false;
        for (size_t q = next_[c]; q != a; q = next_[q]) {
            P2 p = pts_[q];
            if (same(p, pts_[a]) || same(p, pts_[b]) || same(p, pts_[c])) continue;
            if (in_triangle(pts_[a], pts_[b], pts_[c], p)) return false;
        }
        return true;
    }

    void clip_ears(const uint32_t* idx, size_t n) {
        next_.resize(n);
        prev_.resize(n);
        for (size_t i = 0; i < n; ++i) {
            next_[i] = (i + 1) % n;
            prev_[i] = (i + n - 1) % n;
        }
        size_t remaining = n, cur = 0, misses = 0;
        while (remaining > 3) {
            size_t a = prev_[cur], c = next_[cur];
            if (misses < remaining && !is_ear(a, cur, c)) {
                cur = c;
                ++misses;
                continue;
            }
            if (misses >= remaining) cur = most_convex(cur);  // no clean ear: force one
            a = prev_[cur], c = next_[cur];
            emit(idx[a], idx[cur], idx[c]);
            next_[a] = c;
            prev_[c] = a;
            --remaining;
            misses = 0;
            cur = c;
        }
        emit(idx[prev_[cur]], idx[cur], idx[next_[cur]]);
    }

    size_t most_convex(size_t start) const {
        size_t best = start;
        double best_turn = -INFINITY;
        size_t q = start;
        do {
            double t = turn(pts_[prev_[q]], pts_[q], pts_[next_[q]]);
            if (t > best_turn) best = q, best_turn = t;
            q = next_[q];
        } while (q != start);
        return best;
    }

    void emit(uint32_t a, uint32_t b, uint32_t c) {
        if (a == b || b == c || a == c) return;
        out_.insert(out_.end(), {a, b, c});
    }

    const float* positions_;
    std::vector<uint32_t>& out_;
    std::vector<P2> pts_;
    std::vector<size_t> next_, prev_;
};

}  // namespace

std::vector<uint32_t> triangulate(const float* positions, size_t vertex_count,
                                  std::span<const uint32_t> face_offsets,
                                  std::span<const uint32_t> face_indices) {
    std::vector<uint32_t> out;
    if (face_offsets.size() < 2) return out;
    size_t faces = face_offsets.size() - 1;
    const size_t corners = face_offsets.back() - face_offsets.front();
    if (corners > 2 * faces) out.reserve(3 * (corners - 2 * faces));
    PolygonTriangulator polygon(positions, out);
    for (size_t f = 0; f < faces; ++f) {
        const uint32_t* idx = face_indices.data() + face_offsets[f];
        size_t n = face_offsets[f + 1] - face_offsets[f];
        for (size_t i = 0; i < n; ++i)
            if (idx[i] >= vertex_count)
                throw InputError("face " + std::to_string(f) + ": vertex index " +
                                 std::to_string(idx[i]) + " out of range (" +
                                 std::to_string(vertex_count) + " vertices)");
        if (n < 3) continue;
        if (n == 3) {
            if (idx[0] != idx[1] && idx[1] != idx[2] && idx[0] != idx[2])
                out.insert(out.end(), {idx[0], idx[1], idx[2]});
            continue;
        }
        if (n == 4) {  // most faces of most meshes: the same steps, unrolled, in registers
            P2 q[4];
            if (clearly_convex_quad(positions, idx) ||
                (project(positions, idx, 4, q), is_strictly_convex(q, 4))) {
                for (size_t i = 1; i < 3; ++i) {
                    const uint32_t a = idx[0], b = idx[i], c = idx[i + 1];
                    if (a == b || b == c || a == c) continue;
                    out.push_back(a), out.push_back(b), out.push_back(c);
                }
                continue;
            }
        }
        polygon.run(idx, n);
    }
    return out;
}

}  // namespace kb

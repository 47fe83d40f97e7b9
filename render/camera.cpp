#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace kb {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 add(const Vec3& a, const Vec3& b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec3 scale(const Vec3& a, double s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}
double dot(const Vec3& a, const Vec3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalize(const Vec3& a) {
    double l = std::sqrt(dot(a, a));
    return l > 0 ? scale(a, 1 / l) : a;
}

struct Basis {
    Vec3 back, right, up;  // back: from the centre towards the eye
    Vec3 world_up;
};

Basis basis_for(const ViewSettings& view, double azimuth_deg) {
    Vec3 u = view.z_up ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
    Vec3 front = view.z_up ? Vec3{0, -1, 0} : Vec3{0, 0, 1};
    Vec3 side = cross(u, front);  // +X in both conventions
    double az = azimuth_deg * kPi / 180;
    double el = std::clamp(view.elevation_deg, -89.0, 89.0) * kPi / 180;
    Basis b;
    b.world_up = u;
    b.back = add(scale(add(scale(front, std::cos(az)), scale(side, std::sin(az))), std::cos(el)),
                 scale(u, std::sin(el)));
    b.right = normalize(cross(scale(b.back, -1), u));
    b.up = cross(b.right, scale(b.back, -1));
    return b;
}

// The points the framing must keep inside the image, relative to the centre.
std::vector<Vec3> framed_points(const Bounds& bounds, const ViewSettings& view, bool orbit) {
    Vec3 half;
    for (int i = 0; i < 3; ++i)
        half[i] = std::max(0.5 * (double(bounds.max[i]) - bounds.min[i]), 0.0);
    if (half[0] == 0 && half[1] == 0 && half[2] == 0) half = {0.5, 0.5, 0.5};
    std::vector<Vec3> points;
    if (!orbit) {
        for (int c = 0; c < 8; ++c)
            points.push_back({c & 1 ? half[0] : -half[0], c & 2 ? half[1] : -half[1],
                              c & 4 ? half[2] : -half[2]});
        return points;
    }
    // The cylinder the box sweeps about the vertical axis through its centre: two circles,
    // as polygons pushed out far enough to contain them.
    int up = view.z_up ? 2 : 1, a = 0, b = view.z_up ? 1 : 2;
    double radius = std::sqrt(half[a] * half[a] + half[b] * half[b]);
    const int n = 64;
    double outer = radius / std::cos(kPi / n);
    for (int i = 0; i < n; ++i) {
        double t = 2 * kPi * i / n;
        for (double h : {-half[up], half[up]}) {
            Vec3 p{};
            p[a] = outer * std::cos(t);
            p[b] = outer * std::sin(t);
            p[up] = h;
            points.push_back(p);
        }
    }
    return points;
}

// Whether some camera offset in its own plane fits every point into the image, for a camera
// `distance` from the centre. tx, ty: tangents of the half field of view (with margin).
bool fits(const std::vector<Vec3>& points, const Basis& b, double distance, double tx, double ty) {
    double lo_x = -1e300, hi_x = 1e300, lo_y = -1e300, hi_y = 1e300;
    for (const Vec3& q : points) {
        double depth = distance - dot(q, b.back);
        if (depth <= 0) return false;
        double x = dot(q, b.right), y = dot(q, b.up);
        lo_x = std::max(lo_x, x - tx * depth);
        hi_x = std::min(hi_x, x + tx * depth);
        lo_y = std::max(lo_y, y - ty * depth);
        hi_y = std::min(hi_y, y + ty * depth);
    }
    return lo_x <= hi_x && lo_y <= hi_y;
}

// The offset along `axis` that centres the points' projections: the highest and the lowest
// projected coordinate are equally far from the middle. That offset also makes the larger
// of the two as small as it can be, so it fits whenever any offset does.
double centring_shift(const std::vector<Vec3>& points, const Basis& b, const Vec3& axis,
                      double distance) {
    double lo = 1e300, hi = -1e300;
    for (const Vec3& q : points) {
        if (distance - dot(q, b.back) <= 0) return 0;  // camera among the points
        lo = std::min(lo, dot(q, axis));
        hi = std::max(hi, dot(q, axis));
    }
    // g(s) = max_i (x_i - s) / d_i + min_i (x_i - s) / d_i falls as s grows: g(lo) >= 0 >= g(hi).
    auto g = [&](double s) {
        double top = -1e300, bottom = 1e300;
        for (const Vec3& q : points) {
            double v = (dot(q, axis) - s) / (distance - dot(q, b.back));
            top = std::max(top, v);
            bottom = std::min(bottom, v);
        }
        return top + bottom;
    };
    for (int i = 0; i < 100; ++i) {
        double mid = 0.5 * (lo + hi);
        (g(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

void grow_bounds(Bounds& into, const Bounds& b, bool& first) {
    for (int i = 0; i < 3; ++i) {
        into.min[i] = first ? b.min[i] : std::min(into.min[i], b.min[i]);
        into.max[i] = first ? b.max[i] : std::max(into.max[i], b.max[i]);
    }
    first = false;
}

Framing frame_bounds(const Bounds& bounds, const ViewSettings& view, double aspect, bool orbit) {
    Framing f;
    f.aspect = aspect;
    for (int i = 0; i < 3; ++i) f.centre[i] = 0.5 * (double(bounds.min[i]) + bounds.max[i]);
    std::vector<Vec3> points = framed_points(bounds, view, orbit);
    Basis b = basis_for(view, view.azimuth_deg);

    double ty = std::tan(0.5 * view.fov_deg * kPi / 180) * (1 - view.margin);
    double tx = ty * aspect;
    double nearest = 0, farthest = 0, size = 0;  // extent of the points along `back`
    for (const Vec3& q : points) {
        nearest = std::max(nearest, dot(q, b.back));
        farthest = std::min(farthest, dot(q, b.back));
        size = std::max(size, std::sqrt(dot(q, q)));
    }
    if (view.distance > 0) {
        f.distance = view.distance;
    } else {
        // Fitting gets easier with distance: bisect for the closest camera that fits.
        double lo = nearest, hi = std::max(lo, size) * 2;
        while (!fits(points, b, hi, tx, ty)) hi *= 2;
        for (int i = 0; i < 100; ++i) {
            double mid = 0.5 * (lo + hi);
            (fits(points, b, mid, tx, ty) ? hi : lo) = mid;
        }
        f.distance = hi;
    }
    f.shift_right = centring_shift(points, b, b.right, f.distance);
    f.shift_up = centring_shift(points, b, b.up, f.distance);
    double min_depth = f.distance - nearest, max_depth = f.distance - farthest;
    f.near_plane = std::max(0.5 * min_depth, 1e-3 * f.distance);
    f.far_plane = 2 * max_depth + f.near_plane;
    return f;
}

Camera camera_for(const Framing& framing, const ViewSettings& view, double orbit_deg) {
    Basis b = basis_for(view, view.azimuth_deg + orbit_deg);
    Camera c;
    c.eye = add(add(framing.centre, scale(b.back, framing.distance)),
                add(scale(b.right, framing.shift_right), scale(b.up, framing.shift_up)));
    const Vec3 rows[3] = {b.right, b.up, b.back};
    Mat4& v = c.view;
    v = {};
    for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) v[k * 4 + r] = float(rows[r][k]);
        v[12 + r] = float(-dot(rows[r], c.eye));
    }
    v[15] = 1;
    double fy = 1 / std::tan(0.5 * view.fov_deg * kPi / 180);
    double n = framing.near_plane, f = framing.far_plane;
    Mat4& p = c.projection;
    p = {};
    p[0] = float(fy / framing.aspect);
    p[5] = float(fy);
    p[10] = float((f + n) / (n - f));
    p[11] = -1;
    p[14] = float(2 * f * n / (n - f));
    c.up = {dot(b.world_up, b.right), dot(b.world_up, b.up), dot(b.world_up, b.back)};
    return c;
}

}  // namespace kb

#include "samples/figure/figure.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace kb {
namespace {

// ---------------------------------------------------------------- small linear algebra

constexpr double deg(double d) {
    return d * std::numbers::pi / 180;
}
double smoothstep(double a, double b, double x) {
    double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

struct Vec3 {
    double x = 0, y = 0, z = 0;
    friend Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
    friend double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
    friend Vec3 cross(Vec3 a, Vec3 b) {
        return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    }
    friend double length(Vec3 a) { return std::sqrt(dot(a, a)); }
    friend Vec3 normalize(Vec3 a) { return (1 / length(a)) * a; }
    double operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};

constexpr Vec3 kX{1, 0, 0}, kY{0, 1, 0}, kZ{0, 0, 1};

struct Mat3 {
    double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
};
Mat3 operator*(const Mat3& a, const Mat3& b) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
}
Vec3 operator*(const Mat3& a, Vec3 v) {
    return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
            a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
            a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}
Mat3 transpose(const Mat3& a) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
    return r;
}
// Right-handed rotation by `angle` radians about `axis`.
Mat3 rotation(Vec3 axis, double angle) {
    Vec3 k = normalize(axis);
    double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
    Mat3 r;
    r.m[0][0] = c + t * k.x * k.x, r.m[0][1] = t * k.x * k.y - s * k.z;
    r.m[0][2] = t * k.x * k.z + s * k.y, r.m[1][0] = t * k.y * k.x + s * k.z;
    r.m[1][1] = c + t * k.y * k.y, r.m[1][2] = t * k.y * k.z - s * k.x;
    r.m[2][0] = t * k.z * k.x - s * k.y, r.m[2][1] = t * k.z * k.y + s * k.x;
    r.m[2][2] = c + t * k.z * k.z;
    return r;
}
// The smallest rotation taking direction `from` to direction `to`.
Mat3 rotation_between(Vec3 from, Vec3 to) {
    Vec3 a = normalize(from), b = normalize(to), axis = cross(a, b);
    double s = length(axis);
    if (s < 1e-12) return Mat3{};
    return rotation(axis, std::atan2(s, dot(a, b)));
}

struct Affine {  // p -> r p + t
    Mat3 r;
    Vec3 t;
    friend Affine operator*(const Affine& a, const Affine& b) {
        return {a.r * b.r, a.r * b.t + a.t};
    }
    Vec3 operator()(Vec3 p) const { return r * p + t; }
};
// Rotates by r about `pivot`, then moves the pivot to `to`.
Affine about(const Mat3& r, Vec3 pivot, Vec3 to) {
    return {r, to - r * pivot};
}

// ---------------------------------------------------------------- skeleton

enum Bone : uint8_t {
    kRoot,
    kChest,
    kHead,
    kUpperArmR,
    kForearmR,
    kHandR,
    kUpperArmL,
    kForearmL,
    kHandL,
    kThighR,
    kShinR,
    kFootR,
    kThighL,
    kShinL,
    kFootL,
    kBoneCount
};
constexpr Bone kParent[kBoneCount] = {kRoot,     kRoot,  kChest,     kChest,    kUpperArmR,
                                      kForearmR, kChest, kUpperArmL, kForearmL, kRoot,
                                      kThighR,   kShinR, kRoot,      kThighL,   kShinL};
struct Limb {
    Bone upper, lower, end;
};
constexpr Limb kArm[2] = {{kUpperArmR, kForearmR, kHandR}, {kUpperArmL, kForearmL, kHandL}};
constexpr Limb kLeg[2] = {{kThighR, kShinR, kFootR}, {kThighL, kShinL, kFootL}};
double side_sign(int side) {
    return side == 0 ? -1.0 : 1.0;
}  // the right side is -X

constexpr double kArmAbduction = deg(22);  // rest pose: arms slightly away from the body
constexpr double kUpperArm = 0.29, kForearm = 0.255;

// Rest-pose joint positions (metres-ish, Y up, facing +Z) and limb directions.
struct Rig {
    Vec3 joint[kBoneCount];
    Vec3 arm_dir[2], leg_dir[2];
};

Rig rest_rig() {
    Rig rig;
    rig.joint[kRoot] = {0, 0.95, 0};
    rig.joint[kChest] = {0, 1.10, 0};
    rig.joint[kHead] = {0, 1.55, 0};
    for (int side = 0; side < 2; ++side) {
        double s = side_sign(side);
        Vec3 dir{s * std::sin(kArmAbduction), -std::cos(kArmAbduction), 0};
        const Limb& arm = kArm[side];
        rig.arm_dir[side] = dir;
        rig.joint[arm.upper] = {s * 0.185, 1.40, 0};
        rig.joint[arm.lower] = rig.joint[arm.upper] + kUpperArm * dir;
        rig.joint[arm.end] = rig.joint[arm.lower] + kForearm * dir;
        const Limb& leg = kLeg[side];
        rig.joint[leg.upper] = {s * 0.09, 0.93, 0};
        rig.joint[leg.end] = {s * 0.10, 0.085, -0.01};
        rig.joint[leg.lower] = 0.5 * (rig.joint[leg.upper] + rig.joint[leg.end]);
        rig.leg_dir[side] = normalize(rig.joint[leg.end] - rig.joint[leg.upper]);
    }
    return rig;
}

// ---------------------------------------------------------------- parts (closed tubes)

enum class Material { skin, head, torso, arm, leg, shoe };

struct ProfileKey {
    double x;       // distance along the axis from its start
    double ru, rv;  // half extents along u and v
    double cu, cv;  // offsets of the centre along u and v
};
// Where a part bends: vertices within half_width of x blend `before` into `after`.
struct Joint {
    double x, half_width;
    Bone before, after;
};

constexpr int kArcSamples = 1024;

struct Part {
    Vec3 start, end, u_hint;
    std::vector<ProfileKey> keys;       // sorted by x, first at 0, last at the length
    double cap_start = 0, cap_end = 0;  // lengths rounded off into a pole at each end
    double exponent = 2;                // cross-section superellipse; 2 is an ellipse
    std::vector<Joint> joints;          // sorted by x; none: all on `bone`
    Bone bone = kRoot;
    Material material = Material::skin;
    int min_rings = 2, min_segments = 6;
    // Derived by finish():
    Vec3 axis, u, v;
    double length = 0, perimeter = 0;
    std::vector<double> arc;  // meridian length up to x = length * i / kArcSamples
};

struct Section {
    Vec3 center;
    double ru, rv;
};

double interpolate(const std::vector<ProfileKey>& k, double x, double ProfileKey::*f) {
    if (k.size() == 1 || x <= k.front().x) return k.front().*f;
    if (x >= k.back().x) return k.back().*f;
    size_t i = 0;
    while (k[i + 1].x < x) ++i;
    auto slope = [&](size_t j) {  // Catmull-Rom tangent, one-sided at the ends
        size_t a = j == 0 ? 0 : j - 1, b = std::min(j + 1, k.size() - 1);
        return (k[b].*f - k[a].*f) / (k[b].x - k[a].x);
    };
    double h = k[i + 1].x - k[i].x, t = (x - k[i].x) / h, t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * (k[i].*f) + (t3 - 2 * t2 + t) * h * slope(i) +
           (-2 * t3 + 3 * t2) * (k[i + 1].*f) + (t3 - t2) * h * slope(i + 1);
}

Section section(const Part& p, double x) {
    double f = 1;
    if (x < p.cap_start) f *= std::sqrt(std::max(0.0, 1 - std::pow(1 - x / p.cap_start, 2)));
    if (p.length - x < p.cap_end)
        f *= std::sqrt(std::max(0.0, 1 - std::pow(1 - (p.length - x) / p.cap_end, 2)));
    Vec3 c = p.start + x * p.axis + interpolate(p.keys, x, &ProfileKey::cu) * p.u +
             interpolate(p.keys, x, &ProfileKey::cv) * p.v;
    return {c, f * interpolate(p.keys, x, &ProfileKey::ru),
            f * interpolate(p.keys, x, &ProfileKey::rv)};
}

void finish(Part& p) {
    p.length = length(p.end - p.start);
    p.axis = normalize(p.end - p.start);
    p.u = normalize(p.u_hint - dot(p.u_hint, p.axis) * p.axis);
    p.v = cross(p.axis, p.u);  // u x v = axis, so rings wind outward
    p.arc.assign(kArcSamples + 1, 0.0);
    Section prev = section(p, 0);
    for (int i = 1; i <= kArcSamples; ++i) {
        Section s = section(p, p.length * i / kArcSamples);
        double dr = 0.5 * (s.ru + s.rv) - 0.5 * (prev.ru + prev.rv);
        p.arc[i] = p.arc[i - 1] + std::hypot(length(s.center - prev.center), dr);
        p.perimeter = std::max(p.perimeter,
                               2 * std::numbers::pi * std::sqrt(0.5 * (s.ru * s.ru + s.rv * s.rv)));
        prev = s;
    }
}

Part tube(Vec3 start, Vec3 end, Vec3 u_hint) {
    Part p;
    p.start = start, p.end = end, p.u_hint = u_hint;
    return p;
}

std::vector<Part> figure_parts(const Rig& rig) {
    std::vector<Part> parts;
    auto add = [&](Part p) {
        finish(p);
        parts.push_back(std::move(p));
    };
    Part torso = tube({0, 0.80, 0}, {0, 1.52, 0}, kX);  // v points back
    torso.keys = {{0.00, 0.120, 0.085, 0, 0.000},  {0.08, 0.165, 0.110, 0, 0.005},
                  {0.15, 0.172, 0.115, 0, 0.010},  {0.25, 0.150, 0.100, 0, 0.000},
                  {0.33, 0.150, 0.100, 0, -0.005}, {0.45, 0.175, 0.115, 0, -0.015},
                  {0.56, 0.190, 0.110, 0, -0.010}, {0.62, 0.188, 0.100, 0, -0.005},
                  {0.66, 0.165, 0.090, 0, 0.000},  {0.70, 0.090, 0.065, 0, 0.000},
                  {0.72, 0.060, 0.050, 0, 0.000}};
    torso.cap_start = 0.04, torso.cap_end = 0.05, torso.exponent = 2.5;
    torso.joints = {{0.30, 0.13, kRoot, kChest}};
    torso.material = Material::torso, torso.min_rings = 3;
    add(torso);

    Part neck = tube({0, 1.40, -0.01}, {0, 1.63, 0.0}, kX);
    neck.keys = {{0, 0.056, 0.060, 0, 0}};
    neck.cap_start = neck.cap_end = 0.03;
    neck.joints = {{0.13, 0.07, kChest, kHead}};
    add(neck);

    Part head = tube({0, 1.545, 0.01}, {0, 1.80, 0.01}, kX);
    head.keys = {{0.00, 0.074, 0.088, 0, -0.010},
                 {0.07, 0.090, 0.104, 0, -0.005},
                 {0.14, 0.097, 0.108, 0, 0.0},
                 {0.255, 0.090, 0.098, 0, 0.0}};
    head.cap_start = head.cap_end = 0.1275;
    head.bone = kHead, head.material = Material::head, head.min_rings = 3;
    add(head);

    for (int side = 0; side < 2; ++side) {
        const Limb& arm = kArm[side];
        Vec3 dir = rig.arm_dir[side], shoulder = rig.joint[arm.upper];
        Vec3 wrist = rig.joint[arm.end];
        Part a = tube(shoulder - 0.045 * dir, wrist + 0.015 * dir, kZ);
        a.keys = {{0.000, 0.050, 0.050, 0, 0}, {0.060, 0.050, 0.050, 0, 0},
                  {0.200, 0.044, 0.044, 0, 0}, {0.320, 0.036, 0.036, 0, 0},
                  {0.380, 0.038, 0.038, 0, 0}, {0.550, 0.028, 0.024, 0, 0},
                  {0.605, 0.028, 0.022, 0, 0}};
        a.cap_start = 0.05, a.cap_end = 0.02;
        a.joints = {{0.045, 0.06, kChest, arm.upper},
                    {0.045 + kUpperArm, 0.06, arm.upper, arm.lower},
                    {0.045 + kUpperArm + kForearm, 0.03, arm.lower, arm.end}};
        a.material = Material::arm, a.min_rings = 3;
        add(a);

        Part hand = tube(wrist - 0.012 * dir, wrist + 0.185 * dir, kZ);
        hand.keys = {{0.000, 0.028, 0.020, 0, 0},
                     {0.050, 0.043, 0.018, 0, 0},
                     {0.110, 0.045, 0.016, 0, 0},
                     {0.160, 0.040, 0.013, 0, 0},
                     {0.197, 0.032, 0.010, 0, 0}};
        hand.cap_start = 0.02, hand.cap_end = 0.04, hand.exponent = 2.5;
        hand.joints = {{0.012, 0.03, arm.lower, arm.end}};
        add(hand);

        Vec3 thumb_base = wrist + 0.03 * dir + 0.025 * kZ;
        Part thumb = tube(thumb_base, thumb_base + 0.07 * normalize(0.75 * dir + 0.66 * kZ), kX);
        thumb.keys = {{0, 0.013, 0.013, 0, 0}, {0.07, 0.011, 0.011, 0, 0}};
        thumb.cap_start = thumb.cap_end = 0.013;
        thumb.bone = arm.end, thumb.min_segments = 4;
        add(thumb);

        const Limb& leg = kLeg[side];
        Vec3 n = rig.leg_dir[side], hip = rig.joint[leg.upper], ankle = rig.joint[leg.end];
        double thigh = length(rig.joint[leg.lower] - hip);
        double shin = length(ankle - rig.joint[leg.lower]);
        Part l = tube(hip - 0.06 * n, ankle + 0.02 * n, kZ);  // u: front
        l.keys = {{0.000, 0.085, 0.080, 0, 0},
                  {0.060, 0.085, 0.080, 0, 0},
                  {0.150, 0.080, 0.075, 0, 0},
                  {0.300, 0.068, 0.066, 0, 0},
                  {0.450, 0.055, 0.054, 0, 0},
                  {0.490, 0.050, 0.050, 0, 0},
                  {0.560, 0.055, 0.052, -0.008, 0},
                  {0.650, 0.052, 0.050, -0.010, 0},
                  {0.800, 0.040, 0.040, -0.004, 0},
                  {0.880, 0.034, 0.034, 0, 0},
                  {0.06 + thigh + shin + 0.02, 0.034, 0.034, 0, 0}};
        l.cap_start = 0.05, l.cap_end = 0.03;
        l.joints = {{0.06, 0.07, kRoot, leg.upper},
                    {0.06 + thigh, 0.06, leg.upper, leg.lower},
                    {0.06 + thigh + shin, 0.03, leg.lower, leg.end}};
        l.material = Material::leg, l.min_rings = 3;
        add(l);

        double s = side_sign(side);
        Part foot = tube({s * 0.10, 0, -0.075}, {s * 0.105, 0, 0.185}, kX);
        foot.keys = {{0.00, 0.035, 0.040, 0, 0.040},
                     {0.07, 0.042, 0.050, 0, 0.050},
                     {0.17, 0.050, 0.030, 0, 0.030},
                     {0.26, 0.042, 0.022, 0, 0.022}};
        foot.cap_start = 0.035, foot.cap_end = 0.045, foot.exponent = 3;
        foot.bone = leg.end, foot.material = Material::shoe;
        add(foot);
    }
    return parts;
}

// ---------------------------------------------------------------- resolution

struct Layout {
    int rings, segments;  // plus one pole vertex at each end
};

Layout part_layout(const Part& p, double density) {
    long rings = std::lround(p.arc.back() * density) - 1;
    long segments = std::lround(p.perimeter * density);
    return {int(std::max<long>(p.min_rings, rings)), int(std::max<long>(p.min_segments, segments))};
}

size_t figure_vertex_count(const std::vector<Part>& parts, double density) {
    size_t n = 0;
    for (const Part& p : parts) {
        Layout l = part_layout(p, density);
        n += size_t(l.rings) * size_t(l.segments) + 2;
    }
    return n;
}

// Vertices per unit length that brings the vertex count closest to `target`.
double choose_density(const std::vector<Part>& parts, size_t target) {
    double lo = 0, hi = 1;
    while (figure_vertex_count(parts, hi) < target) hi *= 2;
    for (int i = 0; i < 60; ++i) {
        double mid = 0.5 * (lo + hi);
        (figure_vertex_count(parts, mid) < target ? lo : hi) = mid;
    }
    double below = double(figure_vertex_count(parts, lo));
    double above = double(figure_vertex_count(parts, hi));
    return double(target) - below < above - double(target) ? lo : hi;
}

// ---------------------------------------------------------------- rest geometry

struct Rgb {
    float r, g, b;
};
constexpr Rgb kSkin{0.93f, 0.76f, 0.64f}, kHair{0.28f, 0.18f, 0.10f};
constexpr Rgb kShirt{0.80f, 0.22f, 0.20f}, kBelt{0.20f, 0.14f, 0.10f};
constexpr Rgb kTrousers{0.22f, 0.27f, 0.40f}, kShoe{0.12f, 0.10f, 0.09f};
constexpr Rgb kSole{0.04f, 0.04f, 0.04f};

// `x` is the distance along the part's axis, `p` the rest position.
Rgb material_color(Material m, double x, Vec3 p) {
    switch (m) {
        case Material::skin:
            return kSkin;
        case Material::head: {  // hair over the top and the back, hairline above the ears
            Vec3 n{p.x / 0.097, (p.y - 1.6725) / 0.1275, (p.z - 0.01) / 0.108};
            return n.y > 0.35 - 0.85 * std::clamp(-n.z, 0.0, 1.0) ? kHair : kSkin;
        }
        case Material::torso:
            return p.y < 0.975 ? kTrousers : p.y < 1.0 ? kBelt : kShirt;
        case Material::arm:
            return x < 0.185 ? kShirt : kSkin;  // short sleeves
        case Material::leg:
            return kTrousers;
        case Material::shoe:
            return p.y < 0.012 ? kSole : kShoe;
    }
    return kSkin;
}

// A run of consecutive vertices that follow the same two bones with the same weights.
struct SkinSpan {
    uint32_t first, count;
    Bone a, b;
    float w;  // weight of b; a gets 1 - w
};

SkinSpan skin_at(const Part& p, double x, size_t first, size_t count) {
    SkinSpan s{uint32_t(first), uint32_t(count), p.bone, p.bone, 0.0f};
    if (p.joints.empty()) return s;
    const Joint* j = &p.joints.front();
    for (const Joint& k : p.joints)
        if (std::abs(x - k.x) < std::abs(x - j->x)) j = &k;
    s.a = j->before, s.b = j->after;
    s.w = float(smoothstep(j->x - j->half_width, j->x + j->half_width, x));
    return s;
}

struct Writer {
    Mesh& mesh;
    std::vector<SkinSpan>& spans;
    size_t vertex = 0, face = 0, index = 0;
    float min_y = std::numeric_limits<float>::infinity();

    void vertex_at(Vec3 p, const Part& part, double x) {
        float* out = &mesh.positions[3 * vertex];
        out[0] = float(p.x), out[1] = float(p.y), out[2] = float(p.z);
        min_y = std::min(min_y, out[1]);
        if (!mesh.colors.empty()) {
            Rgb c = material_color(part.material, x, p);
            float* rgba = &mesh.colors[4 * vertex];
            rgba[0] = c.r, rgba[1] = c.g, rgba[2] = c.b, rgba[3] = 1.0f;
        }
        ++vertex;
    }
    void polygon(std::initializer_list<size_t> indices) {
        for (size_t i : indices) mesh.face_indices[index++] = uint32_t(i);
        mesh.face_offsets[++face] = uint32_t(index);
    }
};

// Vertex order: start pole, rings from start to end (segment 0 first), end pole.
void write_part(const Part& p, Layout l, Writer& w) {
    const size_t base = w.vertex;
    const int rings = l.rings, segments = l.segments;
    std::vector<double> cu(segments), sv(segments);  // superellipse ring shape
    for (int j = 0; j < segments; ++j) {
        double a = 2 * std::numbers::pi * j / segments, c = std::cos(a), s = std::sin(a);
        cu[j] = std::copysign(std::pow(std::abs(c), 2 / p.exponent), c);
        sv[j] = std::copysign(std::pow(std::abs(s), 2 / p.exponent), s);
    }
    w.spans.push_back(skin_at(p, 0, w.vertex, 1));
    w.vertex_at(section(p, 0).center, p, 0);
    size_t sample = 0;
    for (int i = 0; i < rings; ++i) {  // rings evenly spaced along the meridian
        double target = p.arc.back() * (i + 1) / (rings + 1);
        while (p.arc[sample + 1] < target) ++sample;
        double f = (target - p.arc[sample]) / (p.arc[sample + 1] - p.arc[sample]);
        double x = p.length * (double(sample) + f) / kArcSamples;
        Section s = section(p, x);
        w.spans.push_back(skin_at(p, x, w.vertex, size_t(segments)));
        for (int j = 0; j < segments; ++j)
            w.vertex_at(s.center + (s.ru * cu[j]) * p.u + (s.rv * sv[j]) * p.v, p, x);
    }
    w.spans.push_back(skin_at(p, p.length, w.vertex, 1));
    w.vertex_at(section(p, p.length).center, p, p.length);

    // Counter-clockwise seen from outside: (+angle) x (+axis) points out since u x v = axis.
    auto ring = [&](int i, int j) {
        return base + 1 + size_t(i) * segments + size_t(j % segments);
    };
    const size_t end_pole = base + 1 + size_t(rings) * segments;
    for (int j = 0; j < segments; ++j) w.polygon({base, ring(0, j + 1), ring(0, j)});
    for (int i = 0; i + 1 < rings; ++i)
        for (int j = 0; j < segments; ++j)
            w.polygon({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)});
    for (int j = 0; j < segments; ++j)
        w.polygon({ring(rings - 1, j), ring(rings - 1, j + 1), end_pole});
}

// ---------------------------------------------------------------- poses

using Pose = std::array<Affine, kBoneCount>;  // rest space -> posed space, per bone

// Forward kinematics: bone b turns by r (rest-space axes) about its joint, under its parent.
void turn(const Rig& rig, Pose& pose, Bone b, const Mat3& r) {
    pose[b] = pose[kParent[b]] * about(r, rig.joint[b], rig.joint[b]);
}

// Two-bone IK from the posed hip to `ankle`, knee bending forward; the foot gets the
// posed-space rotation `foot`.
void place_leg(const Rig& rig, Pose& pose, int side, Vec3 ankle, const Mat3& foot) {
    const Limb& leg = kLeg[side];
    Vec3 hip0 = rig.joint[leg.upper], knee0 = rig.joint[leg.lower], ankle0 = rig.joint[leg.end];
    double l1 = length(knee0 - hip0), l2 = length(ankle0 - knee0);
    Vec3 hip = pose[kRoot](hip0);
    Vec3 n = normalize(ankle - hip);
    double d = std::clamp(length(ankle - hip), std::abs(l1 - l2) + 1e-6, (l1 + l2) * (1 - 1e-9));
    Vec3 forward = normalize(kZ - dot(kZ, n) * n);
    double a = (l1 * l1 - l2 * l2 + d * d) / (2 * d);
    Vec3 knee = hip + a * n + std::sqrt(std::max(0.0, l1 * l1 - a * a)) * forward;
    Vec3 reached = hip + d * n;
    pose[leg.upper] = about(rotation_between(knee0 - hip0, knee - hip), hip0, hip);
    pose[leg.lower] = about(rotation_between(ankle0 - knee0, reached - knee), knee0, knee);
    pose[leg.end] = about(foot, ankle0, reached);
}

// t in [0, 1]: raise the right arm, wave the forearm, lower it again.
Pose wave_pose(const Rig& rig, double t) {
    const double up = smoothstep(0, 0.25, t) * (1 - smoothstep(0.75, 1, t));
    const double swing = std::cos(5 * std::numbers::pi * t),
                 flap = std::sin(5 * std::numbers::pi * t);
    Pose pose;
    // Weight onto the left leg: hips shift left and tilt up on that side.
    pose[kRoot] = about(rotation(kZ, deg(2) * up), rig.joint[kRoot],
                        rig.joint[kRoot] + Vec3{0.025 * up, -0.01 * up, 0});
    turn(rig, pose, kChest, rotation(kZ, deg(-3) * up));
    turn(rig, pose, kHead, rotation(kY, deg(-14) * up) * rotation(kX, deg(-4) * up));

    // Right arm: the upper arm to just above horizontal, the forearm up, the palm forward.
    Vec3 dir = rig.arm_dir[0];
    double rest = std::atan2(dir.y, dir.x);
    double raise = std::remainder(deg(165) - rest, 2 * std::numbers::pi);
    double bend = deg(-65) + deg(25) * swing;
    Mat3 twist = rotation(dir, deg(50) * up);
    turn(rig, pose, kUpperArmR, rotation(kY, deg(20) * up) * rotation(kZ, raise * up));
    turn(rig, pose, kForearmR, rotation(kZ, bend * up) * twist);
    turn(
        rig, pose, kHandR,
        transpose(twist) * rotation(kZ, deg(12) * flap * up) * twist * rotation(dir, deg(40) * up));

    turn(rig, pose, kUpperArmL, rotation(kZ, deg(-4) * up));
    turn(rig, pose, kForearmL, rotation(kX, deg(-12) * up));
    turn(rig, pose, kHandL, Mat3{});
    for (int side = 0; side < 2; ++side)
        place_leg(rig, pose, side, rig.joint[kLeg[side].end], Mat3{});
    return pose;
}

// t in [0, 1]: one walk cycle in place, the right foot forward at t = 0 and t = 1.
Pose walk_pose(const Rig& rig, double t) {
    const double cycle = 2 * std::numbers::pi, stride = 0.44;
    Pose pose;
    pose[kRoot] =
        about(rotation(kY, deg(5) * std::cos(cycle * t)), rig.joint[kRoot],
              rig.joint[kRoot] + Vec3{0, -0.04 + 0.012 * std::cos(2 * cycle * (t - 0.3)), 0});
    turn(rig, pose, kChest, rotation(kY, deg(-9) * std::cos(cycle * t)));
    turn(rig, pose, kHead, rotation(kY, deg(4) * std::cos(cycle * t)));
    for (int side = 0; side < 2; ++side) {
        double p = std::fmod(t + (side == 0 ? 0.0 : 0.5), 1.0);
        double c = std::cos(cycle * p);  // 1: this side's leg forward, its arm back
        const Limb& arm = kArm[side];
        turn(rig, pose, arm.upper,
             rotation(kX, deg(18) * c) * rotation(kZ, -side_sign(side) * deg(12)));
        turn(rig, pose, arm.lower, rotation(kX, -deg(15) - deg(15) * std::max(0.0, -c)));
        turn(rig, pose, arm.end, Mat3{});

        Vec3 ankle = rig.joint[kLeg[side].end];
        Mat3 foot;
        if (p < 0.6) {  // stance: the planted foot slides back under the body
            ankle.z += stride / 2 - stride * p / 0.6;
        } else {  // swing: lift, toes down then up, reach forward
            double q = (p - 0.6) / 0.4;
            ankle.z += -stride / 2 + stride * smoothstep(0, 1, q);
            ankle.y += 0.09 * std::sin(std::numbers::pi * q);
            foot = rotation(kX, deg(18) * std::sin(cycle * q));
        }
        place_leg(rig, pose, side, ankle, foot);
    }
    return pose;
}

// Linear blend skinning of every span: out = ((1 - w) M_a + w M_b) rest.
void skin(const std::vector<SkinSpan>& spans, const Pose& pose, const float* rest, float* out) {
    for (const SkinSpan& s : spans) {
        const Affine &a = pose[s.a], &b = pose[s.b];
        const double wa = 1.0 - s.w, wb = s.w;
        float m[3][4];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) m[i][j] = float(wa * a.r.m[i][j] + wb * b.r.m[i][j]);
            m[i][3] = float(wa * a.t[i] + wb * b.t[i]);
        }
        for (size_t v = s.first, end = size_t(s.first) + s.count; v < end; ++v) {
            const float x = rest[3 * v], y = rest[3 * v + 1], z = rest[3 * v + 2];
            for (int i = 0; i < 3; ++i)
                out[3 * v + i] = m[i][0] * x + m[i][1] * y + m[i][2] * z + m[i][3];
        }
    }
}

}  // namespace

std::vector<kb::Mesh> make_figure_poses(const FigureOptions& options) {
    if (options.keyframes < 1)
        throw std::invalid_argument("make_figure_poses: keyframes must be at least 1, got " +
                                    std::to_string(options.keyframes));
    const Rig rig = rest_rig();
    const std::vector<Part> parts = figure_parts(rig);
    const double density = choose_density(parts, options.target_vertices);
    std::vector<Layout> layouts;
    size_t vertices = 0, faces = 0, indices = 0;
    for (const Part& p : parts) {
        Layout l = part_layout(p, density);
        layouts.push_back(l);
        vertices += size_t(l.rings) * l.segments + 2;
        faces += size_t(l.rings + 1) * l.segments;
        indices += size_t(4 * (l.rings - 1) + 6) * l.segments;
    }

    std::vector<kb::Mesh> poses(size_t(options.keyframes));
    kb::Mesh& rest = poses[0];
    rest.positions.resize(3 * vertices);
    if (options.colors) rest.colors.resize(4 * vertices);
    rest.face_offsets.resize(faces + 1);
    rest.face_indices.resize(indices);
    std::vector<SkinSpan> spans;
    Writer writer{rest, spans};
    for (size_t i = 0; i < parts.size(); ++i) write_part(parts[i], layouts[i], writer);

    if (options.uvs) {  // from the rest pose, before any skinning: the same in every pose
        rest.uvs.resize(2 * vertices);
        const double height = 1.8;
        for (size_t v = 0; v < vertices; ++v) {
            const float* p = &rest.positions[3 * v];
            rest.uvs[2 * v] =
                float(std::atan2(double(p[0]), -double(p[2])) / (2 * std::numbers::pi) + 0.5);
            rest.uvs[2 * v + 1] =
                float(std::clamp((double(p[1]) - writer.min_y) / height, 0.0, 1.0));
        }
    }

    // Output space: feet of the rest pose on the ground, then Y or Z up.
    Affine output{Mat3{}, {0, -double(writer.min_y), 0}};
    if (options.z_up) output = Affine{Mat3{{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}}, {}} * output;

    auto make_pose = [&](int k) {
        double t = options.keyframes == 1 ? 0.0 : double(k) / (options.keyframes - 1);
        Pose pose =
            options.motion == FigureOptions::Motion::wave ? wave_pose(rig, t) : walk_pose(rig, t);
        for (Affine& bone : pose) bone = output * bone;
        kb::Mesh& mesh = poses[size_t(k)];
        if (k > 0) {
            mesh.positions.resize(rest.positions.size());
            mesh.colors = rest.colors;
            mesh.uvs = rest.uvs;
            mesh.face_offsets = rest.face_offsets;
            mesh.face_indices = rest.face_indices;
        }
        skin(spans, pose, rest.positions.data(), mesh.positions.data());
    };
    // Poses 1.. in parallel (large figures are mostly memory traffic), pose 0 last: its
    // positions hold the rest pose the others are skinned from.
    std::atomic<int> next{1};
    auto worker = [&] {
        for (int k; (k = next++) < options.keyframes;) make_pose(k);
    };
    size_t threads = vertices < 100000 ? 0
                                       : std::min<size_t>(std::thread::hardware_concurrency(),
                                                          size_t(options.keyframes - 1));
    std::vector<std::thread> pool;
    for (size_t i = 1; i < threads; ++i) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
    make_pose(0);
    return poses;
}

std::vector<uint8_t> make_figure_texture(int size) {
    std::vector<uint8_t> rgb(size_t(size) * size_t(size) * 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double u = (x + 0.5) / size, v = 1.0 - (y + 0.5) / size;
            const bool dark = ((x * 16 / size) + (y * 16 / size)) % 2 == 1;
            const double h = 6.0 * u, level = (dark ? 0.55 : 0.95) * (0.6 + 0.4 * v);
            const double rgb_hue[3] = {std::clamp(std::fabs(h - 3.0) - 1.0, 0.0, 1.0),
                                       std::clamp(2.0 - std::fabs(h - 2.0), 0.0, 1.0),
                                       std::clamp(2.0 - std::fabs(h - 4.0), 0.0, 1.0)};
            uint8_t* px = &rgb[(size_t(y) * size_t(size) + size_t(x)) * 3];
            for (int c = 0; c < 3; ++c)
                px[c] = uint8_t(std::lround(255.0 * level * (0.35 + 0.65 * rgb_hue[c])));
        }
    return rgb;
}

PoseSet make_figure_pose_set(const FigureOptions& options) {
    PoseSet set;
    int k = 0;
    for (Mesh& m : make_figure_poses(options))
        add_pose(set, std::move(m), "k" + std::to_string(k++));
    return set;
}

}  // namespace kb

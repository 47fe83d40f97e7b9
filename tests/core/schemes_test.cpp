// Every scheme against an independent float64 reference written from the definitions in
// docs/schemes.md#the-schemes: the curve is evaluated directly on random 3D keyframes (no
// weights), then compared with sum_k w_k K_k from scheme_weights.
#include "core/schemes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace kb {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 operator+(const Vec3& a, const Vec3& b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec3 operator-(const Vec3& a, const Vec3& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 operator*(double s, const Vec3& a) {
    return {s * a[0], s * a[1], s * a[2]};
}
double distance(const Vec3& a, const Vec3& b) {
    Vec3 d = a - b;
    return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// Deterministic on every standard library (distributions are not).
double unit_random(std::mt19937_64& rng) {
    return double(rng() >> 11) * 0x1p-53;
}

std::vector<Vec3> random_points(size_t p, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<Vec3> points(p);
    for (Vec3& v : points)
        for (double& c : v) c = 2 * unit_random(rng) - 1;
    return points;
}

std::vector<double> test_times(size_t p, bool uniform) {
    std::vector<double> times(p);
    std::mt19937_64 rng(1000 + p);
    double t = 0.3;  // t_0 != 0 on purpose
    for (size_t k = 0; k < p; ++k) {
        times[k] = t;
        t += uniform ? 0.25 : 0.05 + 0.6 * unit_random(rng);
    }
    return times;
}

// Which piece to use when t lies on the boundary of two.
enum class Side { left, right };

// Index of the interval [lo[i], hi[i]] holding t, by a plain scan.
size_t find_piece(const std::vector<double>& lo, const std::vector<double>& hi, double t,
                  Side side) {
    size_t n = lo.size();
    if (side == Side::right) {
        for (size_t i = n; i-- > 0;)
            if (lo[i] <= t) return i;
        return 0;
    }
    for (size_t i = 0; i < n; ++i)
        if (t <= hi[i]) return i;
    return n - 1;
}

Vec3 ref_linear(const std::vector<double>& T, const std::vector<Vec3>& K, double t, Side side) {
    std::vector<double> lo(T.begin(), T.end() - 1), hi(T.begin() + 1, T.end());
    size_t i = find_piece(lo, hi, t, side);
    double s = (t - T[i]) / (T[i + 1] - T[i]);
    return (1 - s) * K[i] + s * K[i + 1];
}

Vec3 ref_bezier2(const std::vector<double>& T, const std::vector<Vec3>& K, double t, Side side,
                 bool through) {
    size_t p = T.size();
    struct Piece {
        size_t a, b;  // first and last key
    };
    std::vector<Piece> pieces;
    for (size_t j = 0; j < (p - 1) / 2; ++j) pieces.push_back({2 * j, 2 * j + 2});
    if (p % 2 == 0) pieces.push_back({p - 2, p - 1});
    std::vector<double> lo, hi;
    for (const Piece& pc : pieces) {
        lo.push_back(T[pc.a]);
        hi.push_back(T[pc.b]);
    }
    Piece pc = pieces[find_piece(lo, hi, t, side)];
    double u = (t - T[pc.a]) / (T[pc.b] - T[pc.a]);
    if (pc.b == pc.a + 1) return (1 - u) * K[pc.a] + u * K[pc.b];
    Vec3 c = K[pc.a + 1];
    if (through) {
        // Solve F(t_mid) = K_mid for the control point C.
        double um = (T[pc.a + 1] - T[pc.a]) / (T[pc.b] - T[pc.a]);
        c = (1 / (2 * um * (1 - um))) *
            (K[pc.a + 1] - (1 - um) * (1 - um) * K[pc.a] - um * um * K[pc.b]);
    }
    return (1 - u) * (1 - u) * K[pc.a] + 2 * u * (1 - u) * c + u * u * K[pc.b];
}

Vec3 de_casteljau(std::vector<Vec3> points, double u) {
    for (size_t n = points.size(); n > 1; --n)
        for (size_t k = 0; k + 1 < n; ++k) points[k] = (1 - u) * points[k] + u * points[k + 1];
    return points[0];
}

Vec3 ref_bezier(const std::vector<double>& T, const std::vector<Vec3>& K, double t) {
    return de_casteljau(K, (t - T.front()) / (T.back() - T.front()));
}

Vec3 ref_catmull_rom(const std::vector<double>& T, const std::vector<Vec3>& K, double t,
                     Side side) {
    size_t p = T.size();
    std::vector<Vec3> m(p);
    m[0] = (1 / (T[1] - T[0])) * (K[1] - K[0]);
    m[p - 1] = (1 / (T[p - 1] - T[p - 2])) * (K[p - 1] - K[p - 2]);
    for (size_t i = 1; i + 1 < p; ++i) m[i] = (1 / (T[i + 1] - T[i - 1])) * (K[i + 1] - K[i - 1]);
    std::vector<double> lo(T.begin(), T.end() - 1), hi(T.begin() + 1, T.end());
    size_t i = find_piece(lo, hi, t, side);
    double h = T[i + 1] - T[i];
    double s = (t - T[i]) / h;
    double h00 = (1 + 2 * s) * (1 - s) * (1 - s);
    double h10 = s * (1 - s) * (1 - s);
    double h01 = s * s * (3 - 2 * s);
    double h11 = s * s * (s - 1);
    return h00 * K[i] + (h * h10) * m[i] + h01 * K[i + 1] + (h * h11) * m[i + 1];
}

// Cox-de Boor by its recursive definition. Side::right uses half-open spans [U_i, U_i+1),
// Side::left (U_i, U_i+1]; 0/0 terms are 0.
double cox_de_boor(const std::vector<double>& U, size_t i, size_t k, double u, Side side) {
    if (k == 0) {
        if (side == Side::right) return U[i] <= u && u < U[i + 1] ? 1 : 0;
        return U[i] < u && u <= U[i + 1] ? 1 : 0;
    }
    double a = 0, b = 0;
    if (U[i + k] != U[i]) a = (u - U[i]) / (U[i + k] - U[i]) * cox_de_boor(U, i, k - 1, u, side);
    if (U[i + k + 1] != U[i + 1])
        b = (U[i + k + 1] - u) / (U[i + k + 1] - U[i + 1]) * cox_de_boor(U, i + 1, k - 1, u, side);
    return a + b;
}

Vec3 ref_bspline(const std::vector<double>& T, const std::vector<Vec3>& K, double t, Side side) {
    size_t p = T.size();
    size_t d = std::min<size_t>(3, p - 1);
    std::vector<double> U;
    for (size_t k = 0; k <= d; ++k) U.push_back(0);
    for (size_t k = 1; k + d < p; ++k) U.push_back(double(k));
    for (size_t k = 0; k <= d; ++k) U.push_back(double(p - d));
    double u = double(p - d) * (t - T.front()) / (T.back() - T.front());
    u = std::clamp(u, 0.0, double(p - d));
    // The ends of the parameter range belong to the only span that reaches them.
    if (u == 0) side = Side::right;
    if (u == double(p - d)) side = Side::left;
    Vec3 f{0, 0, 0};
    for (size_t k = 0; k < p; ++k) f = f + cox_de_boor(U, k, d, u, side) * K[k];
    return f;
}

Vec3 reference(Scheme scheme, const std::vector<double>& T, const std::vector<Vec3>& K, double t,
               Side side) {
    t = std::clamp(t, T.front(), T.back());
    switch (scheme) {
        case Scheme::linear:
            return ref_linear(T, K, t, side);
        case Scheme::bezier2:
            return ref_bezier2(T, K, t, side, false);
        case Scheme::bezier2_through:
            return ref_bezier2(T, K, t, side, true);
        case Scheme::bezier:
            return ref_bezier(T, K, t);
        case Scheme::catmull_rom:
            return ref_catmull_rom(T, K, t, side);
        case Scheme::bspline:
            return ref_bspline(T, K, t, side);
    }
    return {};
}

Vec3 blend(const std::vector<KeyWeight>& w, const std::vector<Vec3>& K) {
    Vec3 f{0, 0, 0};
    for (const KeyWeight& kw : w) f = f + kw.weight * K[kw.key];
    return f;
}

// Boundaries between polynomial pieces, computed here from docs/schemes.md#where-the-pieces-meet.
std::vector<double> ref_boundaries(Scheme scheme, const std::vector<double>& T) {
    size_t p = T.size();
    std::vector<double> b;
    switch (scheme) {
        case Scheme::linear:
        case Scheme::catmull_rom:
            b = T;
            break;
        case Scheme::bezier2:
        case Scheme::bezier2_through:
            for (size_t k = 0; k < p; k += 2) b.push_back(T[k]);
            if (p % 2 == 0) b.push_back(T[p - 1]);
            break;
        case Scheme::bezier:
            b = {T.front(), T.back()};
            break;
        case Scheme::bspline: {
            size_t n = p - std::min<size_t>(3, p - 1);
            for (size_t k = 0; k <= n; ++k)
                b.push_back(T.front() + (T.back() - T.front()) * double(k) / double(n));
            break;
        }
    }
    return b;
}

size_t max_nonzero(Scheme scheme, size_t p) {
    switch (scheme) {
        case Scheme::linear:
            return 2;
        case Scheme::bezier2:
        case Scheme::bezier2_through:
            return 3;
        case Scheme::catmull_rom:
            return 4;
        case Scheme::bspline:
            return std::min<size_t>(4, p);
        case Scheme::bezier:
            return p;
    }
    return 0;
}

// The keyframes the scheme passes through exactly.
std::vector<size_t> interpolated_keys(Scheme scheme, size_t p) {
    std::vector<size_t> keys;
    switch (scheme) {
        case Scheme::linear:
        case Scheme::bezier2_through:
        case Scheme::catmull_rom:
            for (size_t k = 0; k < p; ++k) keys.push_back(k);
            break;
        case Scheme::bezier2:
            for (size_t k = 0; k < p; k += 2) keys.push_back(k);
            if (p % 2 == 0) keys.push_back(p - 1);  // end of the final linear interval
            break;
        case Scheme::bezier:
        case Scheme::bspline:
            keys = {0, p - 1};
            break;
    }
    return keys;
}

const std::vector<Scheme> kAllSchemes = all_schemes();

struct Case {
    Scheme scheme;
    size_t p;
    bool uniform;
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
    std::string name = scheme_name(info.param.scheme);
    std::replace(name.begin(), name.end(), '-', '_');
    return name + "_p" + std::to_string(info.param.p) +
           (info.param.uniform ? "_uniform" : "_irregular");
}

std::vector<Case> all_cases() {
    std::vector<Case> cases;
    for (Scheme s : kAllSchemes)
        for (size_t p : {2, 3, 4, 5, 6, 7, 11})
            for (bool uniform : {true, false}) cases.push_back({s, p, uniform});
    return cases;
}

class SchemeReference : public testing::TestWithParam<Case> {};

// Checks the weights at t: well formed, sum 1, and the blended point equals the
// reference from `sides` (both sides at a boundary).
void check_at(const Case& c, const std::vector<double>& T, const std::vector<Vec3>& K, double t,
              std::initializer_list<Side> sides) {
    SCOPED_TRACE("t = " + std::to_string(t));
    std::vector<KeyWeight> w = scheme_weights(c.scheme, T, t);
    ASSERT_FALSE(w.empty());
    double sum = 0;
    size_t nonzero = 0;
    for (size_t i = 0; i < w.size(); ++i) {
        ASSERT_LT(w[i].key, T.size());
        if (i > 0) {
            ASSERT_LT(w[i - 1].key, w[i].key) << "keys must increase";
        }
        ASSERT_TRUE(std::isfinite(w[i].weight));
        sum += w[i].weight;
        nonzero += w[i].weight != 0;
    }
    EXPECT_NEAR(sum, 1.0, 1e-13);
    EXPECT_LE(nonzero, max_nonzero(c.scheme, c.p));
    Vec3 f = blend(w, K);
    for (Side side : sides)
        EXPECT_LT(distance(f, reference(c.scheme, T, K, t, side)), 1e-12)
            << (side == Side::left ? "left piece" : "right piece");
}

TEST_P(SchemeReference, MatchesFloat64Reference) {
    const Case& c = GetParam();
    std::vector<double> T = test_times(c.p, c.uniform);
    std::vector<Vec3> K = random_points(c.p, 42 + c.p);
    double t0 = T.front(), t1 = T.back();

    for (int i = 0; i < 200; ++i) {
        double t = i == 199 ? t1 : t0 + (t1 - t0) * double(i) / 199;
        check_at(c, T, K, t, {Side::right});
    }
    for (double t : T) check_at(c, T, K, t, {Side::left, Side::right});
    for (double b : ref_boundaries(c.scheme, T)) {
        check_at(c, T, K, b, {Side::left, Side::right});
        check_at(c, T, K, b - 1e-12, {Side::left});
        check_at(c, T, K, b + 1e-12, {Side::right});
    }
    // Outside the keyframe times: clamped to the ends.
    check_at(c, T, K, t0 - 1, {Side::right});
    check_at(c, T, K, t1 + 1, {Side::left});
}

TEST_P(SchemeReference, HitsItsKeyframesExactly) {
    const Case& c = GetParam();
    std::vector<double> T = test_times(c.p, c.uniform);
    for (size_t k : interpolated_keys(c.scheme, c.p)) {
        std::vector<KeyWeight> w = scheme_weights(c.scheme, T, T[k]);
        ASSERT_EQ(w.size(), 1u) << "key " << k;
        EXPECT_EQ(w[0].key, k);
        EXPECT_EQ(w[0].weight, 1.0);
    }
}

TEST_P(SchemeReference, ClampsTimeToTheKeyframes) {
    const Case& c = GetParam();
    std::vector<double> T = test_times(c.p, c.uniform);
    auto same = [&](double a, double b) {
        std::vector<KeyWeight> wa = scheme_weights(c.scheme, T, a);
        std::vector<KeyWeight> wb = scheme_weights(c.scheme, T, b);
        ASSERT_EQ(wa.size(), wb.size());
        for (size_t i = 0; i < wa.size(); ++i) {
            EXPECT_EQ(wa[i].key, wb[i].key);
            EXPECT_EQ(wa[i].weight, wb[i].weight);
        }
    };
    same(T.front() - 10, T.front());
    same(-INFINITY, T.front());
    same(NAN, T.front());
    same(T.back() + 10, T.back());
    same(INFINITY, T.back());
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, SchemeReference, testing::ValuesIn(all_cases()), case_name);

TEST(SchemeBezier, HighDegreeIsFiniteAndSumsToOne) {
    for (size_t p : {64, 200, 1000}) {
        SCOPED_TRACE("p = " + std::to_string(p));
        std::vector<double> T = test_times(p, false);
        for (int i = 0; i <= 100; ++i) {
            double t = T.front() + (T.back() - T.front()) * i / 100.0;
            std::vector<KeyWeight> w = scheme_weights(Scheme::bezier, T, t);
            double sum = 0;
            for (const KeyWeight& kw : w) {
                ASSERT_TRUE(std::isfinite(kw.weight));
                ASSERT_GE(kw.weight, 0.0);
                sum += kw.weight;
            }
            EXPECT_NEAR(sum, 1.0, 1e-12);
        }
    }
}

TEST(SchemeBezier, HighDegreeMatchesDeCasteljau) {
    for (size_t p : {64, 200}) {
        SCOPED_TRACE("p = " + std::to_string(p));
        std::vector<double> T = test_times(p, true);
        std::vector<Vec3> K = random_points(p, 7);
        for (int i = 0; i <= 100; ++i) {
            double t = T.front() + (T.back() - T.front()) * i / 100.0;
            Vec3 f = blend(scheme_weights(Scheme::bezier, T, t), K);
            EXPECT_LT(distance(f, ref_bezier(T, K, t)), 1e-12) << "t = " << t;
        }
    }
}

TEST(SchemeBezier, BernsteinValuesForCubic) {
    // p = 4 at u = 1/4: C(3,k) u^k (1-u)^(3-k) = 27/64, 27/64, 9/64, 1/64.
    std::vector<KeyWeight> w = scheme_weights(Scheme::bezier, {0, 1, 2, 4}, 1.0);
    ASSERT_EQ(w.size(), 4u);
    EXPECT_DOUBLE_EQ(w[0].weight, 27.0 / 64);
    EXPECT_DOUBLE_EQ(w[1].weight, 27.0 / 64);
    EXPECT_DOUBLE_EQ(w[2].weight, 9.0 / 64);
    EXPECT_DOUBLE_EQ(w[3].weight, 1.0 / 64);
}

TEST(SchemeBezier2, WeightsFromThePaper) {
    // Midway through the first segment: (1-u)^2, 2u(1-u), u^2 at u = 1/2.
    std::vector<KeyWeight> w = scheme_weights(Scheme::bezier2, {0, 1, 2, 3, 4}, 1.0);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_EQ(w[0].key, 0u);
    EXPECT_DOUBLE_EQ(w[0].weight, 0.25);
    EXPECT_DOUBLE_EQ(w[1].weight, 0.5);
    EXPECT_DOUBLE_EQ(w[2].weight, 0.25);
    // p even: the last interval is linear.
    w = scheme_weights(Scheme::bezier2, {0, 1, 2, 3}, 2.5);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_EQ(w[0].key, 2u);
    EXPECT_DOUBLE_EQ(w[0].weight, 0.5);
    EXPECT_EQ(w[1].key, 3u);
    EXPECT_DOUBLE_EQ(w[1].weight, 0.5);
}

TEST(SchemeCatmullRom, UniformIsTheClassicSpline) {
    // Uniform interior interval at s = 1/2: (-1, 9, 9, -1) / 16.
    std::vector<KeyWeight> w = scheme_weights(Scheme::catmull_rom, {0, 1, 2, 3}, 1.5);
    ASSERT_EQ(w.size(), 4u);
    EXPECT_DOUBLE_EQ(w[0].weight, -1.0 / 16);
    EXPECT_DOUBLE_EQ(w[1].weight, 9.0 / 16);
    EXPECT_DOUBLE_EQ(w[2].weight, 9.0 / 16);
    EXPECT_DOUBLE_EQ(w[3].weight, -1.0 / 16);
}

TEST(SchemeBspline, UniformCubicInTheMiddle) {
    // p = 7, d = 3: knots 0 0 0 0 1 2 3 4 4 4 4. At u = 2 (t = 3), a fully interior knot:
    // the uniform cubic B-spline weights 1/6, 2/3, 1/6 on keys 2, 3, 4.
    std::vector<double> T = {0, 0.1, 0.5, 1.7, 2, 5, 6};  // only t_0 and t_6 matter
    std::vector<KeyWeight> w = scheme_weights(Scheme::bspline, T, 3.0);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_EQ(w[0].key, 2u);
    EXPECT_NEAR(w[0].weight, 1.0 / 6, 1e-15);
    EXPECT_NEAR(w[1].weight, 2.0 / 3, 1e-15);
    EXPECT_NEAR(w[2].weight, 1.0 / 6, 1e-15);
}

TEST(SchemeNames, RoundTrip) {
    std::vector<std::string> names = scheme_names();
    ASSERT_EQ(names.size(), 6u);
    EXPECT_EQ(names[0], "bezier2");
    for (size_t i = 0; i < names.size(); ++i) {
        std::optional<Scheme> s = parse_scheme(names[i]);
        ASSERT_TRUE(s.has_value()) << names[i];
        EXPECT_EQ(int(*s), int(i));
        EXPECT_EQ(names[i], scheme_name(*s));
    }
    EXPECT_EQ(std::string(scheme_name(Scheme::bezier2_through)), "bezier2-through");
    EXPECT_EQ(std::string(scheme_name(Scheme::catmull_rom)), "catmull-rom");
    EXPECT_FALSE(parse_scheme("Bezier2").has_value());
    EXPECT_FALSE(parse_scheme("cubic").has_value());
    EXPECT_FALSE(parse_scheme("").has_value());
}

TEST(SchemeSegments, TimesAndDegrees) {
    std::vector<double> T = test_times(7, false);
    for (Scheme s : kAllSchemes) {
        std::vector<double> got = scheme_segment_times(s, T);
        std::vector<double> want = ref_boundaries(s, T);
        ASSERT_EQ(got.size(), want.size()) << scheme_name(s);
        for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-15);
        EXPECT_EQ(got.front(), T.front());
        EXPECT_EQ(got.back(), T.back());
    }
    EXPECT_EQ(scheme_segment_times(Scheme::bezier2, {0, 1, 2, 3}), (std::vector<double>{0, 2, 3}));
    EXPECT_EQ(scheme_degree(Scheme::linear, 5), 1);
    EXPECT_EQ(scheme_degree(Scheme::bezier2, 2), 1);
    EXPECT_EQ(scheme_degree(Scheme::bezier2_through, 5), 2);
    EXPECT_EQ(scheme_degree(Scheme::bezier, 11), 10);
    EXPECT_EQ(scheme_degree(Scheme::catmull_rom, 2), 3);
    EXPECT_EQ(scheme_degree(Scheme::bspline, 3), 2);
    EXPECT_EQ(scheme_degree(Scheme::bspline, 11), 3);
}

// Within one piece every weight is a polynomial of the scheme's degree: its
// (degree+1)-th finite difference vanishes.
TEST(SchemeSegments, WeightsArePolynomialsOfTheDegreeOnEachPiece) {
    for (Scheme s : kAllSchemes) {
        for (size_t p : {3, 6}) {
            std::vector<double> T = test_times(p, false);
            std::vector<double> b = scheme_segment_times(s, T);
            int deg = scheme_degree(s, p);
            for (size_t seg = 0; seg + 1 < b.size(); ++seg) {
                double a = b[seg], h = (b[seg + 1] - b[seg]) / (deg + 2);
                for (size_t key = 0; key < p; ++key) {
                    // (deg+1)-th forward difference at deg+2 interior points.
                    std::vector<double> v;
                    for (int i = 0; i <= deg + 1; ++i) {
                        double w = 0;
                        for (const KeyWeight& kw : scheme_weights(s, T, a + h * (i + 0.5)))
                            if (kw.key == key) w = kw.weight;
                        v.push_back(w);
                    }
                    for (int order = 0; order <= deg; ++order)
                        for (size_t i = 0; i + 1 < v.size() - order; ++i) v[i] = v[i + 1] - v[i];
                    EXPECT_NEAR(v[0], 0.0, 1e-9)
                        << scheme_name(s) << " p=" << p << " segment " << seg << " key " << key;
                }
            }
        }
    }
}

}  // namespace
}  // namespace kb

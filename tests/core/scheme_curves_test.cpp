#include "core/scheme_curves.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/timeline.h"

namespace kb {
namespace {

std::vector<double> dense_weights(Scheme s, const std::vector<double>& times, double t) {
    std::vector<double> w(times.size(), 0.0);
    for (const KeyWeight& kw : scheme_weights(s, times, t)) w[kw.key] = kw.weight;
    return w;
}

std::vector<double> irregular_times(size_t p) {
    std::vector<double> t = {0.3};
    for (size_t k = 1; k < p; ++k) t.push_back(t.back() + 0.05 + 0.37 * double((k * 7) % 5));
    return t;
}

// Times to check: 500 spread over the range plus every keyframe time and piece boundary.
std::vector<double> check_times(const std::vector<double>& times,
                                const std::vector<double>& boundaries) {
    std::vector<double> out(times.begin(), times.end());
    out.insert(out.end(), boundaries.begin(), boundaries.end());
    double a = times.front(), b = times.back();
    for (int i = 0; i < 500; ++i) out.push_back(a + (b - a) * i / 499.0);
    return out;
}

const Scheme kExact[] = {Scheme::linear,      Scheme::bezier2, Scheme::bezier2_through,
                         Scheme::catmull_rom, Scheme::bspline, Scheme::bezier};

TEST(SchemeCurves, PolynomialsAndCubicSplineKeysReproduceEveryWeight) {
    for (Scheme s : kExact)
        for (size_t p : {2, 3, 4, 5, 6, 11})
            for (bool uniform : {true, false}) {
                if (s == Scheme::bezier && p > 4) continue;
                std::vector<double> times = uniform ? uniform_key_times(p, 0) : irregular_times(p);
                auto curves = scheme_weight_polynomials(s, times);
                ASSERT_TRUE(curves) << scheme_name(s) << " p " << p;
                EXPECT_EQ(curves->times, scheme_segment_times(s, times));
                CubicSplineKeys keys = cubic_spline_keys(*curves, times.front(), times.back());
                EXPECT_EQ(keys.times, curves->times);
                for (double t : check_times(times, curves->times)) {
                    std::vector<double> want = dense_weights(s, times, t);
                    for (size_t k = 0; k < p; ++k) {
                        ASSERT_NEAR(curves->weight(k, t), want[k], 1e-9)
                            << scheme_name(s) << " p " << p << " uniform " << uniform << " t " << t
                            << " key " << k;
                        ASSERT_NEAR(keys.evaluate(k, t), want[k], 1e-9)
                            << "Hermite " << scheme_name(s) << " p " << p << " uniform " << uniform
                            << " t " << t << " key " << k;
                    }
                }
            }
}

TEST(SchemeCurves, ClippedRangeAddsItsEnds) {
    std::vector<double> times = irregular_times(7);
    for (Scheme s : {Scheme::catmull_rom, Scheme::bezier2, Scheme::bspline}) {
        auto curves = scheme_weight_polynomials(s, times);
        ASSERT_TRUE(curves);
        double a = times[1] + 0.01, b = times[5] - 0.02;
        CubicSplineKeys keys = cubic_spline_keys(*curves, a, b);
        EXPECT_EQ(keys.times.front(), a);
        EXPECT_EQ(keys.times.back(), b);
        for (int i = 0; i <= 200; ++i) {
            double t = a + (b - a) * i / 200.0;
            std::vector<double> want = dense_weights(s, times, t);
            for (size_t k = 0; k < times.size(); ++k)
                ASSERT_NEAR(keys.evaluate(k, t), want[k], 1e-9) << scheme_name(s) << " t " << t;
        }
        CubicSplineKeys one = cubic_spline_keys(*curves, a, a);
        ASSERT_EQ(one.times.size(), 1u);
        EXPECT_NEAR(one.evaluate(2, a), dense_weights(s, times, a)[2], 1e-12);
    }
}

TEST(SchemeCurves, PieceBoundaries) {
    std::vector<double> t = {0, 1, 2, 3, 4, 5};
    EXPECT_EQ(scheme_weight_polynomials(Scheme::bezier2, t)->times,
              (std::vector<double>{0, 2, 4, 5}));
    EXPECT_EQ(scheme_weight_polynomials(Scheme::linear, t)->times, t);
    std::vector<double> knots = scheme_weight_polynomials(Scheme::bspline, t)->times;
    ASSERT_EQ(knots.size(), 4u);  // p - d + 1 = 6 - 3 + 1
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(knots[j], 5.0 * j / 3, 1e-15);
    std::vector<double> t7 = {0, 1, 2, 3, 4, 5, 6};
    EXPECT_EQ(scheme_weight_polynomials(Scheme::bezier2_through, t7)->times,
              (std::vector<double>{0, 2, 4, 6}));
}

TEST(SchemeCurves, HighDegreeBezierIsNotRepresentable) {
    for (size_t p : {5, 6, 11, 64})
        EXPECT_FALSE(scheme_weight_polynomials(Scheme::bezier, uniform_key_times(p, 0)))
            << "p " << p;
    EXPECT_TRUE(scheme_weight_polynomials(Scheme::bezier, uniform_key_times(4, 0)));
}

TEST(SchemeCurves, TangentsAreScaledBySeconds) {
    // Linear over [0, 2]: w_1 = t / 2 has slope 0.5 per second at both keys.
    auto curves = scheme_weight_polynomials(Scheme::linear, {0, 2});
    CubicSplineKeys keys = cubic_spline_keys(*curves, 0, 2);
    ASSERT_EQ(keys.times.size(), 2u);
    EXPECT_NEAR(keys.out_tangents[0 * 2 + 1], 0.5, 1e-12);
    EXPECT_NEAR(keys.in_tangents[1 * 2 + 1], 0.5, 1e-12);
    EXPECT_EQ(keys.in_tangents[0 * 2 + 1], 0.0);   // ignored by glTF
    EXPECT_EQ(keys.out_tangents[1 * 2 + 1], 0.0);  // ignored by glTF
    EXPECT_NEAR(keys.values[1 * 2 + 1], 1.0, 1e-12);
}

}  // namespace
}  // namespace kb

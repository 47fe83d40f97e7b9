#include "core/scheme_curves.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace kb {

namespace {

constexpr int kSamples = 4;

// Chebyshev nodes of [0, 1]: strictly inside the piece (so scheme_weights evaluates this
// piece, not a neighbour) and well conditioned.
std::array<double, kSamples> sample_points() {
    std::array<double, kSamples> x{};
    for (int i = 0; i < kSamples; ++i)
        x[i] = 0.5 - 0.5 * std::cos((2 * i + 1) * std::numbers::pi / (2 * kSamples));
    return x;
}

// inverse[j][i]: coefficient j of the cubic through the samples y_i is sum_i inverse[j][i] y_i.
using Matrix = std::array<std::array<double, kSamples>, kSamples>;
Matrix inverse_vandermonde(const std::array<double, kSamples>& x) {
    Matrix a{}, inv{};
    for (int i = 0; i < kSamples; ++i) {
        double p = 1;
        for (int j = 0; j < kSamples; ++j, p *= x[i]) a[i][j] = p;
        inv[i][i] = 1;
    }
    // Gauss-Jordan with partial pivoting: a becomes I, inv becomes a^-1.
    for (int c = 0; c < kSamples; ++c) {
        int pivot = c;
        for (int r = c + 1; r < kSamples; ++r)
            if (std::fabs(a[r][c]) > std::fabs(a[pivot][c])) pivot = r;
        std::swap(a[c], a[pivot]);
        std::swap(inv[c], inv[pivot]);
        double d = a[c][c];
        for (int j = 0; j < kSamples; ++j) a[c][j] /= d, inv[c][j] /= d;
        for (int r = 0; r < kSamples; ++r) {
            if (r == c) continue;
            double f = a[r][c];
            for (int j = 0; j < kSamples; ++j) a[r][j] -= f * a[c][j], inv[r][j] -= f * inv[c][j];
        }
    }
    return inv;
}

}  // namespace

size_t WeightPolynomials::piece_of(double t) const {
    size_t i = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    return std::clamp<size_t>(i, 1, piece_count()) - 1;
}

double WeightPolynomials::weight(size_t s, size_t key, double t) const {
    const double* c = &coefficients[(s * keyframes + key) * 4];
    double x = (t - times[s]) / (times[s + 1] - times[s]);
    return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}

double WeightPolynomials::derivative(size_t s, size_t key, double t) const {
    const double* c = &coefficients[(s * keyframes + key) * 4];
    double h = times[s + 1] - times[s];
    double x = (t - times[s]) / h;
    return (c[1] + x * (2 * c[2] + x * 3 * c[3])) / h;
}

std::optional<WeightPolynomials> scheme_weight_polynomials(Scheme scheme,
                                                           const std::vector<double>& key_times) {
    const size_t p = key_times.size();
    if (p < 2 || scheme_degree(scheme, p) > 3) return std::nullopt;
    WeightPolynomials out;
    out.times = scheme_segment_times(scheme, key_times);
    out.keyframes = p;
    out.coefficients.assign(out.piece_count() * p * 4, 0.0);

    const auto x = sample_points();
    const Matrix inv = inverse_vandermonde(x);
    std::vector<double> y(kSamples * p);  // y[i * p + k] = w_k at sample i
    for (size_t s = 0; s < out.piece_count(); ++s) {
        double a = out.times[s], h = out.times[s + 1] - a;
        std::fill(y.begin(), y.end(), 0.0);
        for (int i = 0; i < kSamples; ++i)
            for (const KeyWeight& w : scheme_weights(scheme, key_times, a + x[i] * h))
                y[i * p + w.key] = w.weight;
        for (size_t k = 0; k < p; ++k) {
            double* c = &out.coefficients[(s * p + k) * 4];
            for (int j = 0; j < kSamples; ++j)
                for (int i = 0; i < kSamples; ++i) c[j] += inv[j][i] * y[i * p + k];
        }
    }
    return out;
}

double CubicSplineKeys::evaluate(size_t key, double t) const {
    const size_t n = times.size();
    if (n == 1 || t <= times.front()) return values[key];
    if (t >= times.back()) return values[(n - 1) * keyframes + key];
    size_t i = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    double td = times[i + 1] - times[i];
    double s = (t - times[i]) / td, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * values[i * keyframes + key] +
           td * (s3 - 2 * s2 + s) * out_tangents[i * keyframes + key] +
           (-2 * s3 + 3 * s2) * values[(i + 1) * keyframes + key] +
           td * (s3 - s2) * in_tangents[(i + 1) * keyframes + key];
}

CubicSplineKeys cubic_spline_keys(const WeightPolynomials& curves, double start, double end) {
    CubicSplineKeys keys;
    const size_t p = curves.keyframes;
    keys.keyframes = p;
    keys.times.push_back(start);
    for (double b : curves.times)
        if (b > start && b < end) keys.times.push_back(b);
    if (end > start) keys.times.push_back(end);

    const size_t n = keys.times.size();
    keys.in_tangents.assign(n * p, 0.0);
    keys.values.assign(n * p, 0.0);
    keys.out_tangents.assign(n * p, 0.0);
    if (n == 1) {
        for (size_t k = 0; k < p; ++k) keys.values[k] = curves.weight(k, start);
        return keys;
    }
    for (size_t i = 0; i + 1 < n; ++i) {
        double a = keys.times[i], b = keys.times[i + 1];
        size_t s = curves.piece_of(0.5 * (a + b));  // the one piece between these keys
        for (size_t k = 0; k < p; ++k) {
            keys.values[i * p + k] = curves.weight(s, k, a);
            keys.out_tangents[i * p + k] = curves.derivative(s, k, a);
            keys.in_tangents[(i + 1) * p + k] = curves.derivative(s, k, b);
            if (i + 2 == n) keys.values[(i + 1) * p + k] = curves.weight(s, k, b);
        }
    }
    return keys;
}

}  // namespace kb

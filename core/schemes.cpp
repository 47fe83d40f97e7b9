#include "core/schemes.h"

#include <algorithm>
#include <array>
#include <cstddef>

namespace kb {

namespace {

struct Name {
    Scheme scheme;
    const char* name;
};
constexpr Name kNames[] = {
    {Scheme::bezier2, "bezier2"},         {Scheme::bezier2_through, "bezier2-through"},
    {Scheme::bezier, "bezier"},           {Scheme::linear, "linear"},
    {Scheme::catmull_rom, "catmull-rom"}, {Scheme::bspline, "bspline"},
};

// The interval [times[i], times[i+1]] holding t, i in [0, p - 2]. At a keyframe time the
// interval to its right is taken (the last one at t_last).
size_t interval_of(const std::vector<double>& times, double t) {
    size_t i = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    return std::clamp<size_t>(i, 1, times.size() - 1) - 1;
}

// Appends (key, weight) unless the weight is exactly zero.
void add(std::vector<KeyWeight>& out, size_t key, double weight) {
    if (weight != 0) out.push_back({uint32_t(key), weight});
}

std::vector<KeyWeight> linear_weights(const std::vector<double>& times, size_t i, double t) {
    double s = (t - times[i]) / (times[i + 1] - times[i]);
    std::vector<KeyWeight> out;
    add(out, i, 1 - s);
    add(out, i + 1, s);
    return out;
}

// Quadratic segments (K_2j, K_2j+1, K_2j+2); with p even the last interval is linear.
std::vector<KeyWeight> bezier2_weights(const std::vector<double>& times, double t, bool through) {
    size_t p = times.size();
    size_t i = interval_of(times, t);
    size_t j = i / 2;
    if (j >= (p - 1) / 2) return linear_weights(times, i, t);
    size_t a = 2 * j;
    double span = times[a + 2] - times[a];
    double u = (t - times[a]) / span;
    double v = 1 - u;
    std::vector<KeyWeight> out;
    if (!through) {
        add(out, a, v * v);
        add(out, a + 1, 2 * u * v);
        add(out, a + 2, u * u);
        return out;
    }
    // Same expression as u, so r is exactly 1 at t_2j+1 and the keyframe is hit exactly.
    double um = (times[a + 1] - times[a]) / span;
    double vm = 1 - um;
    double r = (u * v) / (um * vm);
    add(out, a, v * v - r * (vm * vm));
    add(out, a + 1, r);
    add(out, a + 2, u * u - r * (um * um));
    return out;
}

// Bernstein basis of degree p - 1 by the de Casteljau recurrence on the basis itself:
// b^j_k = (1 - u) b^{j-1}_k + u b^{j-1}_{k-1}. Only convex combinations, so no overflow
// and no cancellation for any p; tails underflow to 0 and are left out.
std::vector<KeyWeight> bezier_weights(const std::vector<double>& times, double t) {
    size_t p = times.size();
    double u = (t - times.front()) / (times.back() - times.front());
    double v = 1 - u;
    std::vector<double> b(p, 0.0);
    b[0] = 1;
    for (size_t j = 1; j < p; ++j) {
        b[j] = u * b[j - 1];
        for (size_t k = j - 1; k > 0; --k) b[k] = v * b[k] + u * b[k - 1];
        b[0] = v * b[0];
    }
    std::vector<KeyWeight> out;
    out.reserve(p);
    for (size_t k = 0; k < p; ++k) add(out, k, b[k]);
    return out;
}

// Cubic Hermite on [t_i, t_i+1] with m_i = (K_hi - K_lo) / (t_hi - t_lo), lo = max(i-1, 0),
// hi = min(i+1, p-1): the one-sided ends and the central interior tangents in one rule.
std::vector<KeyWeight> catmull_rom_weights(const std::vector<double>& times, double t) {
    size_t p = times.size();
    size_t i = interval_of(times, t);
    double h = times[i + 1] - times[i];
    double s = (t - times[i]) / h;
    double s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1;
    double h10 = s3 - 2 * s2 + s;
    double h01 = -2 * s3 + 3 * s2;
    double h11 = s3 - s2;

    size_t base = i > 0 ? i - 1 : 0;  // weights live on keys base ... base + 3
    std::array<double, 4> w{};
    auto tangent = [&](size_t k, double coef) {  // adds coef * m_k
        size_t lo = k > 0 ? k - 1 : 0;
        size_t hi = std::min(k + 1, p - 1);
        double c = coef / (times[hi] - times[lo]);
        w[hi - base] += c;
        w[lo - base] -= c;
    };
    w[i - base] += h00;
    w[i + 1 - base] += h01;
    tangent(i, h * h10);
    tangent(i + 1, h * h11);

    std::vector<KeyWeight> out;
    size_t last = std::min(base + 3, p - 1);
    for (size_t k = base; k <= last; ++k) add(out, k, w[k - base]);
    return out;
}

// Clamped uniform B-spline of degree d = min(3, p - 1): knots U_k = clamp(k - d, 0, p - d),
// k = 0 ... p + d, so span s (U_s <= u < U_s+1) is s = d + floor(u). Basis by the
// Cox-de Boor triangle (The NURBS Book, A2.2).
std::vector<KeyWeight> bspline_weights(const std::vector<double>& times, double t) {
    size_t p = times.size();
    size_t d = std::min<size_t>(3, p - 1);
    double segments = double(p - d);
    // (t - t0) / T first: exactly 1 at t_last, so u lands exactly on the last knot.
    double u = (t - times.front()) / (times.back() - times.front()) * segments;
    size_t s = std::min(d + size_t(u), p - 1);  // u at the last knot: the last span
    auto knot = [&](size_t k) { return std::clamp(double(k) - double(d), 0.0, segments); };

    std::array<double, 4> n{}, left{}, right{};
    n[0] = 1;
    for (size_t j = 1; j <= d; ++j) {
        left[j] = u - knot(s + 1 - j);
        right[j] = knot(s + j) - u;
        double saved = 0;
        for (size_t r = 0; r < j; ++r) {
            double temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
    std::vector<KeyWeight> out;
    for (size_t r = 0; r <= d; ++r) add(out, s - d + r, n[r]);
    return out;
}

}  // namespace

const char* scheme_name(Scheme scheme) {
    for (const Name& n : kNames)
        if (n.scheme == scheme) return n.name;
    return "?";
}

std::optional<Scheme> parse_scheme(const std::string& name) {
    for (const Name& n : kNames)
        if (name == n.name) return n.scheme;
    return std::nullopt;
}

std::vector<std::string> scheme_names() {
    std::vector<std::string> names;
    for (const Name& n : kNames) names.push_back(n.name);
    return names;
}

std::vector<Scheme> all_schemes() {
    std::vector<Scheme> schemes;
    for (const Name& n : kNames) schemes.push_back(n.scheme);
    return schemes;
}

std::vector<KeyWeight> scheme_weights(Scheme scheme, const std::vector<double>& times, double t) {
    if (times.size() < 2) return {{0, 1.0}};
    if (!(t > times.front())) t = times.front();  // NaN too
    if (t > times.back()) t = times.back();
    switch (scheme) {
        case Scheme::bezier2:
            return bezier2_weights(times, t, false);
        case Scheme::bezier2_through:
            return bezier2_weights(times, t, true);
        case Scheme::bezier:
            return bezier_weights(times, t);
        case Scheme::linear:
            return linear_weights(times, interval_of(times, t), t);
        case Scheme::catmull_rom:
            return catmull_rom_weights(times, t);
        case Scheme::bspline:
            return bspline_weights(times, t);
    }
    return {};
}

std::vector<double> scheme_segment_times(Scheme scheme, const std::vector<double>& times) {
    size_t p = times.size();
    if (p < 2) return times;
    switch (scheme) {
        case Scheme::linear:
        case Scheme::catmull_rom:
            return times;
        case Scheme::bezier2:
        case Scheme::bezier2_through: {
            std::vector<double> out;
            for (size_t k = 0; k < p; k += 2) out.push_back(times[k]);
            if (p % 2 == 0) out.push_back(times.back());
            return out;
        }
        case Scheme::bezier:
            return {times.front(), times.back()};
        case Scheme::bspline: {
            size_t segments = p - std::min<size_t>(3, p - 1);
            double t0 = times.front(), span = times.back() - t0;
            std::vector<double> out(segments + 1);
            for (size_t k = 0; k <= segments; ++k)
                out[k] = t0 + span * (double(k) / double(segments));
            out.back() = times.back();
            return out;
        }
    }
    return times;
}

int scheme_degree(Scheme scheme, size_t keyframes) {
    int p = int(keyframes);
    if (p < 2) return 0;
    switch (scheme) {
        case Scheme::linear:
            return 1;
        case Scheme::bezier2:
        case Scheme::bezier2_through:
            return p == 2 ? 1 : 2;
        case Scheme::bezier:
            return p - 1;
        case Scheme::catmull_rom:
            return 3;
        case Scheme::bspline:
            return std::min(3, p - 1);
    }
    return 0;
}

size_t scheme_support(Scheme scheme, size_t keyframes) {
    size_t n = keyframes;
    switch (scheme) {
        case Scheme::linear:
            n = 2;
            break;
        case Scheme::bezier2:
        case Scheme::bezier2_through:
            n = 3;
            break;
        case Scheme::catmull_rom:
        case Scheme::bspline:
            n = 4;
            break;
        case Scheme::bezier:
            break;
    }
    return std::min(n, keyframes);
}

}  // namespace kb

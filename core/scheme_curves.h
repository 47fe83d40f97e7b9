#pragma once
// The schemes' weights as polynomial pieces in time, for glTF's CUBICSPLINE animation
// (`--gltf-curve exact`): keys at the piece boundaries whose Hermite tangents reproduce
// every weight exactly between the keys, not only at the baked frames.
#include <cstddef>
#include <optional>
#include <vector>

#include "core/schemes.h"

namespace kb {

// Every weight w_k(t), k = 0 ... p-1, as one polynomial of degree <= 3 per piece.
struct WeightPolynomials {
    std::vector<double> times;  // piece boundaries t_0 < ... < t_S (scheme_segment_times)
    size_t keyframes = 0;       // p: weights per piece
    // coefficients[(s * keyframes + k) * 4 + j] = c_j: on piece s, w_k(t) = sum_j c_j x^j
    // with x = (t - times[s]) / (times[s + 1] - times[s]) in [0, 1].
    std::vector<double> coefficients;

    size_t piece_count() const { return times.size() - 1; }
    // The piece holding t: the one to its right at a boundary, the last one at t_S; t is
    // clamped to [t_0, t_S].
    size_t piece_of(double t) const;
    // w_key(t) and dw_key/dt (per second) on piece s (t may lie outside it: extrapolated).
    double weight(size_t s, size_t key, double t) const;
    double derivative(size_t s, size_t key, double t) const;
    // On the piece holding t.
    double weight(size_t key, double t) const { return weight(piece_of(t), key, t); }
};

// The scheme's weights as polynomial pieces: linear and catmull-rom between all keyframe
// times, bezier2 and bezier2-through between even ones (and linear over the last interval
// when p is even), bspline between its uniform knot times, bezier as one piece. The
// coefficients come from sampling scheme_weights at 4 points inside each piece and solving
// the 4 x 4 Vandermonde system in double (exact for a cubic up to rounding).
// nullopt when a piece has degree > 3 and cubic splines cannot represent it: bezier with
// more than 4 keyframes.
std::optional<WeightPolynomials> scheme_weight_polynomials(Scheme scheme,
                                                           const std::vector<double>& key_times);

// Keys for a glTF CUBICSPLINE sampler (glTF 2.0 Appendix C): on [t_i, t_i+1] with
// td = t_i+1 - t_i and s = (t - t_i) / td,
//   w(t) = (2s^3 - 3s^2 + 1) v_i + td (s^3 - 2s^2 + s) b_i + (-2s^3 + 3s^2) v_i+1
//          + td (s^3 - s^2) a_i+1
// with values v, out-tangents b and in-tangents a in weight per second. One polynomial
// piece lies between two neighbouring keys, so this is that polynomial exactly.
struct CubicSplineKeys {
    std::vector<double> times;
    size_t keyframes = 0;  // weights per key
    // [i * keyframes + k] for key i and weight k.
    std::vector<double> in_tangents, values, out_tangents;

    // glTF's Hermite between the keys; clamped to the first and last key outside them.
    double evaluate(size_t key, double t) const;
};

// Keys at `start`, at every piece boundary strictly between `start` and `end`, and at
// `end` (start <= end, both inside [t_0, t_S]; one key when they are equal). Values come
// from the piece to the right of a key, so they equal the bake's weights there. The
// first in-tangent and the last out-tangent, which glTF ignores, are 0.
CubicSplineKeys cubic_spline_keys(const WeightPolynomials& curves, double start, double end);

}  // namespace kb

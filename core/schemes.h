#pragma once
// Interpolation schemes as weights (docs/schemes.md): the frame at time t is
// F(t) = sum_k w_k(t) K_k with sum_k w_k = 1. Every scheme but `bezier` has at most 4
// non-zero weights.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kb {

enum class Scheme { bezier2, bezier2_through, bezier, linear, catmull_rom, bspline };

struct KeyWeight {
    uint32_t key;   // keyframe index
    double weight;  // may be negative (catmull-rom, bezier2-through)
};

// The same keyframes with exactly the same weights, in the same order.
inline bool same_weights(const std::vector<KeyWeight>& a, const std::vector<KeyWeight>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].key != b[i].key || a[i].weight != b[i].weight) return false;
    return true;
}

// The scheme's name as on the command line ("bezier2-through").
const char* scheme_name(Scheme scheme);
std::optional<Scheme> parse_scheme(const std::string& name);
// All names, in the order of the enum.
std::vector<std::string> scheme_names();
// Every scheme, in the same order.
std::vector<Scheme> all_schemes();

// The weights of the keyframes for time t. `times` are the keyframe times (strictly
// increasing, at least 2). t is clamped to [times.front(), times.back()]. Entries are in
// increasing key order; zero weights may be left out.
std::vector<KeyWeight> scheme_weights(Scheme scheme, const std::vector<double>& times, double t);

// The times where the scheme's polynomial pieces meet, first and last keyframe time
// included, increasing: all keyframe times (linear, catmull-rom), the even ones and the
// last (bezier2, bezier2-through), t_0 and t_last (bezier), the p - d + 1 uniform knot
// times (bspline). Between two neighbours every weight is one polynomial in t.
std::vector<double> scheme_segment_times(Scheme scheme, const std::vector<double>& times);

// The highest polynomial degree in t of the weights on one piece (1 for linear, 2 for the
// quadratic Béziers, 3 for catmull-rom, min(3, p - 1) for bspline, p - 1 for bezier).
int scheme_degree(Scheme scheme, size_t keyframes);

// The scheme's support: how many keyframes one frame uses at most, so how many the bake
// loop's window holds (core/key_window.h; docs/schemes.md#the-keyframe-window): 2 for linear,
// 3 for bezier2 and bezier2-through (the segment's three), 4 for catmull-rom and bspline,
// every keyframe for the global bezier. Never more than `keyframes`.
size_t scheme_support(Scheme scheme, size_t keyframes);

}  // namespace kb

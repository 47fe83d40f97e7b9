#include "core/suggest.h"

#include <algorithm>
#include <cstdint>

namespace kb {

namespace {

char lower(char c) {
    return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c;
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
size_t edit_distance(const std::string& a, const std::string& b) {
    const size_t n = a.size(), m = b.size();
    std::vector<size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
    for (size_t j = 0; j <= m; ++j) prev[j] = j;
    for (size_t i = 1; i <= n; ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= m; ++j) {
            size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1]))
                cur[j] = std::min(cur[j], prev2[j - 2] + 1);
        }
        prev2.swap(prev);
        prev.swap(cur);
    }
    return prev[m];
}

}  // namespace

std::string closest_name(const std::string& value, const std::vector<std::string>& candidates) {
    if (value.empty()) return "";
    std::string best;
    size_t best_distance = SIZE_MAX;
    for (const std::string& c : candidates) {
        size_t d = edit_distance(value, c);
        size_t allowed = std::max<size_t>(1, std::max(value.size(), c.size()) / 3);
        if (c != value && d <= allowed && d < best_distance) {
            best = c;
            best_distance = d;
        }
    }
    if (!best.empty()) return best;
    std::string prefixed;
    for (const std::string& c : candidates)
        if (c.size() > value.size() && c.compare(0, value.size(), value) == 0) {
            if (!prefixed.empty()) return "";  // ambiguous
            prefixed = c;
        }
    return prefixed;
}

std::string did_you_mean(const std::string& value, const std::vector<std::string>& candidates) {
    std::string name = closest_name(value, candidates);
    return name.empty() ? "" : " (did you mean \"" + name + "\"?)";
}

}  // namespace kb

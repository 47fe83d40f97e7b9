#pragma once
// Small helpers the benchmarks share: wall-clock timing and pose names.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace kb::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Best of `reps` runs of fn, in seconds (the least disturbed run on a shared machine).
template <typename F>
double best_seconds(int reps, F&& fn) {
    double best = 1e30;
    for (int r = 0; r < reps; ++r) {
        auto start = Clock::now();
        fn();
        best = std::min(best, seconds_since(start));
    }
    return best;
}

// "k0", "k1", ...; built with snprintf: GCC 12 warns falsely (-Wrestrict) on
// "k" + std::to_string(k).
inline std::string key_name(int k) {
    char name[16];
    std::snprintf(name, sizeof name, "k%d", k);
    return name;
}

}  // namespace kb::bench

#pragma once
// Wall-clock seconds: the timings every command reports (--json "seconds") and the
// benchmarks' best-of-N runs.
#include <algorithm>
#include <chrono>

namespace kb {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Best of `reps` runs of fn, in seconds (the least disturbed run on a shared machine).
template <typename F>
double best_seconds(int reps, F&& fn) {
    double best = 1e30;
    for (int r = 0; r < reps; ++r) {
        auto start = std::chrono::steady_clock::now();
        fn();
        best = std::min(best, seconds_since(start));
    }
    return best;
}

}  // namespace kb

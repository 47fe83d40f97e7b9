#pragma once
// Small helpers the benchmarks share: the clock (timing itself is core/stopwatch.h) and
// pose names.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "core/stopwatch.h"

namespace kb::bench {

using Clock = std::chrono::steady_clock;

// "k0", "k1", ...; built with snprintf: GCC 12 warns falsely (-Wrestrict) on
// "k" + std::to_string(k).
inline std::string key_name(int k) {
    char name[16];
    std::snprintf(name, sizeof name, "k%d", k);
    return name;
}

}  // namespace kb::bench

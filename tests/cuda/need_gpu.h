#pragma once
// KB_NEED_GPU(): the first line of a test that needs a usable CUDA device. Where none is,
// the test is skipped (ctest shows it as skipped, not passed), or fails instead under
// KEYBAKE_REQUIRE_GPU=1 (scripts/gpu-check.sh), so a GPU machine cannot skip silently.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "cuda/cuda_backend.h"

namespace kb::test {

inline bool require_gpu() {
    const char* v = std::getenv("KEYBAKE_REQUIRE_GPU");
    return v && *v && std::string(v) != "0";
}

}  // namespace kb::test

#define KB_NEED_GPU()                                                                        \
    do {                                                                                     \
        ::kb::CudaDeviceStatus gpu_ = ::kb::probe_cuda_device();                             \
        if (!gpu_.usable) {                                                                  \
            if (::kb::test::require_gpu()) FAIL() << "KEYBAKE_REQUIRE_GPU: " << gpu_.reason; \
            GTEST_SKIP() << "no usable CUDA device: " << gpu_.reason;                        \
        }                                                                                    \
    } while (0)

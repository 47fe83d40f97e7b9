#pragma once
// What one GPU thread does for one vertex: core/blend.h's kernel body for each of its C
// components (3 for positions, 4 for colours). Plain C++ off the GPU, so the CPU tests
// run exactly the code the kernel runs.
#include <cstddef>

#include "core/blend.h"

namespace kb {

// out[C v + c] = sum_k weights[k] keys[k][C v + c], c = 0 .. C-1, N keys.
template <int N, int C>
KB_HOST_DEVICE inline void blend_vertex(const float* const* keys, const float* weights, size_t v,
                                        float* out) {
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
    for (int c = 0; c < C; ++c) out[C * v + c] = blend_fixed<N>(keys, weights, C * v + c);
}

// The same for any number of keys (the degree p-1 Bézier).
template <int C>
KB_HOST_DEVICE inline void blend_vertex_any(const float* const* keys, const float* weights,
                                            int count, size_t v, float* out) {
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
    for (int c = 0; c < C; ++c) out[C * v + c] = blend_any(keys, weights, count, C * v + c);
}

}  // namespace kb

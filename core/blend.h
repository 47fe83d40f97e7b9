#pragma once
// The blend kernel body: out[i] = sum_k w_k * K_k[i] — the paper's Algorithm 1
// generalised to any scheme's weights. One function for the CPU backend and the CUDA
// kernel, so the CPU tests check the arithmetic the GPU runs.
#include <cstddef>

#if defined(__CUDACC__)
#define KB_HOST_DEVICE __host__ __device__
#else
#define KB_HOST_DEVICE
#endif

namespace kb {

// Keys a blend reads in its fixed-count form; the global Bézier uses blend_any.
constexpr int kMaxFixedKeys = 4;

// N keys, unrolled: what the CPU loop vectorises and the GPU runs for bezier2 (N = 3).
template <int N>
KB_HOST_DEVICE inline float blend_fixed(const float* const* keys, const float* weights, size_t i) {
    float s = weights[0] * keys[0][i];
#if defined(__CUDA_ARCH__)  // the device pass only: the host compiler does not know it
#pragma unroll
#endif
    for (int k = 1; k < N; ++k) s += weights[k] * keys[k][i];
    return s;
}

// Any number of keys (the degree p-1 Bézier over all keyframes).
KB_HOST_DEVICE inline float blend_any(const float* const* keys, const float* weights, int count,
                                      size_t i) {
    float s = 0.0f;
    for (int k = 0; k < count; ++k) s += weights[k] * keys[k][i];
    return s;
}

}  // namespace kb

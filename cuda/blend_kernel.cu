// The blend kernel (the paper's Algorithm 1, generalised): one thread per vertex, running
// cuda/blend_vertex.h, the same code the CPU tests run.
#include "cuda/blend_vertex.h"
#include "cuda/kernels.h"

namespace kb::cuda {

namespace {

template <int N, int C>
__global__ void blend_fixed_kernel(FixedKeys keys, size_t first, size_t count,
                                   float* __restrict__ out) {
    size_t v = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
    if (v < count) blend_vertex<N, C>(keys.keys, keys.weights, first + v, out);
}

template <int C>
__global__ void blend_any_kernel(const float* const* __restrict__ keys,
                                 const float* __restrict__ weights, int key_count, size_t first,
                                 size_t count, float* __restrict__ out) {
    size_t v = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
    if (v < count) blend_vertex_any<C>(keys, weights, key_count, first + v, out);
}

unsigned grid_for(size_t count, int block) {
    return unsigned((count + block - 1) / block);
}

template <int N, int C>
cudaError_t launch_fixed(const FixedKeys& keys, size_t first, size_t count, float* out, int block,
                         cudaStream_t stream) {
    blend_fixed_kernel<N, C><<<grid_for(count, block), block, 0, stream>>>(keys, first, count, out);
    return cudaGetLastError();
}

template <int C>
cudaError_t launch_fixed_keys(const FixedKeys& keys, size_t first, size_t count, float* out,
                              int block, cudaStream_t stream) {
    switch (keys.count) {
        case 1:
            return launch_fixed<1, C>(keys, first, count, out, block, stream);
        case 2:
            return launch_fixed<2, C>(keys, first, count, out, block, stream);
        case 3:
            return launch_fixed<3, C>(keys, first, count, out, block, stream);
        case 4:
            return launch_fixed<4, C>(keys, first, count, out, block, stream);
        default:
            return cudaErrorInvalidValue;
    }
}

}  // namespace

cudaError_t launch_blend_fixed(const FixedKeys& keys, int components, size_t first, size_t count,
                               float* out, int block, cudaStream_t stream) {
    if (count == 0) return cudaSuccess;
    if (components == 3) return launch_fixed_keys<3>(keys, first, count, out, block, stream);
    if (components == 4) return launch_fixed_keys<4>(keys, first, count, out, block, stream);
    return cudaErrorInvalidValue;
}

cudaError_t launch_blend_any(const float* const* keys, const float* weights, int key_count,
                             int components, size_t first, size_t count, float* out, int block,
                             cudaStream_t stream) {
    if (count == 0) return cudaSuccess;
    unsigned grid = grid_for(count, block);
    if (components == 3)
        blend_any_kernel<3>
            <<<grid, block, 0, stream>>>(keys, weights, key_count, first, count, out);
    else if (components == 4)
        blend_any_kernel<4>
            <<<grid, block, 0, stream>>>(keys, weights, key_count, first, count, out);
    else
        return cudaErrorInvalidValue;
    return cudaGetLastError();
}

namespace {

__global__ void delay_kernel(unsigned long long nanoseconds) {
    unsigned long long start, now;
    asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(start));
    do {
        __nanosleep(10000);
        asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(now));
    } while (now - start < nanoseconds);
}

}  // namespace

cudaError_t launch_delay(unsigned microseconds, cudaStream_t stream) {
    delay_kernel<<<1, 1, 0, stream>>>(1000ull * microseconds);
    return cudaGetLastError();
}

cudaError_t check_kernel_image() {
    cudaFuncAttributes attributes;
    return cudaFuncGetAttributes(&attributes, blend_fixed_kernel<3, 3>);
}

const char* blend_fixed_kernel_name(int key_count, int components) {
    static const char* const names[2][kMaxFixedKeys] = {
        {"blend_fixed_kernel<1,3>", "blend_fixed_kernel<2,3>", "blend_fixed_kernel<3,3>",
         "blend_fixed_kernel<4,3>"},
        {"blend_fixed_kernel<1,4>", "blend_fixed_kernel<2,4>", "blend_fixed_kernel<3,4>",
         "blend_fixed_kernel<4,4>"}};
    if (key_count < 1 || key_count > kMaxFixedKeys || components < 3 || components > 4)
        return "blend_fixed_kernel";
    return names[components - 3][key_count - 1];
}

}  // namespace kb::cuda

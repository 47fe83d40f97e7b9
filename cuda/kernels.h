#pragma once
// Host-side launchers of the kernels in blend_kernel.cu and normals_kernel.cu. Each one
// launches with one thread per vertex (or triangle), grid = ceil(count / block), and
// returns the launch's status (cudaGetLastError), never throwing.
#include <cuda_runtime_api.h>

#include <cstddef>
#include <cstdint>

#include "core/blend.h"

namespace kb::cuda {

// Up to kMaxFixedKeys keys, passed by value as kernel parameters: a frame sends nothing
// else to the device.
struct FixedKeys {
    const float* keys[kMaxFixedKeys];  // device arrays, #V by components
    float weights[kMaxFixedKeys];
    int count;  // 1 .. kMaxFixedKeys
};

// out[C v + c] for v in [first, first + count): the blend of keys.count keys.
// components: 3 (positions) or 4 (colours).
cudaError_t launch_blend_fixed(const FixedKeys& keys, int components, size_t first, size_t count,
                               float* out, int block, cudaStream_t stream);

// The same for `key_count` keys whose device pointers and weights are in device memory
// (keys: key_count pointers, weights: key_count floats).
cudaError_t launch_blend_any(const float* const* keys, const float* weights, int key_count,
                             int components, size_t first, size_t count, float* out, int block,
                             cudaStream_t stream);

// Face pass: face_normals[3 t ..] = (b - a) x (c - a) of triangle t (#T by 3 indices).
cudaError_t launch_face_normals(const float* positions, const uint32_t* triangles,
                                size_t triangle_count, float* face_normals, int block,
                                cudaStream_t stream);

// Vertex gather: normal of v = normalised sum of face_normals[t] over the triangles t in
// vertex_triangles[vertex_offsets[v] .. vertex_offsets[v+1]) (in increasing t, one entry
// per corner), (0, 0, 1) when the sum is zero: core/normals.h's result, with no atomics.
cudaError_t launch_vertex_normals(const float* face_normals, const uint32_t* vertex_offsets,
                                  const uint32_t* vertex_triangles, size_t vertex_count,
                                  float* normals, int block, cudaStream_t stream);

// One thread that spins for `microseconds` on `stream` (the device's clock): what a test
// queues before each keyframe upload, so that a blend that does not wait for its upload
// reads the buffer before the keyframe is in it.
cudaError_t launch_delay(unsigned microseconds, cudaStream_t stream);

// cudaSuccess when the blend kernel has code the current device can run (a real image or
// PTX it can compile), else the error (cudaErrorNoKernelImageForDevice...).
cudaError_t check_kernel_image();

// The kernel names for messages ("blend_fixed_kernel<3,3>").
const char* blend_fixed_kernel_name(int key_count, int components);

}  // namespace kb::cuda

// Area-weighted vertex normals of a blended frame, with core/normals.cpp's arithmetic:
// a face pass (one thread per triangle) then a vertex gather (one thread per vertex) that
// sums its triangles in increasing order. No float atomics, so every run gives the same
// bits, and the same bits as the CPU (the build uses --fmad=false).
#include "cuda/kernels.h"

namespace kb::cuda {

namespace {

__global__ void face_normals_kernel(const float* __restrict__ positions,
                                    const uint32_t* __restrict__ triangles, size_t triangle_count,
                                    float* __restrict__ face_normals) {
    size_t t = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
    if (t >= triangle_count) return;
    const float* a = positions + 3 * size_t(triangles[3 * t]);
    const float* b = positions + 3 * size_t(triangles[3 * t + 1]);
    const float* c = positions + 3 * size_t(triangles[3 * t + 2]);
    float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    float* n = face_normals + 3 * t;
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

__global__ void vertex_normals_kernel(const float* __restrict__ face_normals,
                                      const uint32_t* __restrict__ vertex_offsets,
                                      const uint32_t* __restrict__ vertex_triangles,
                                      size_t vertex_count, float* __restrict__ normals) {
    size_t v = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
    if (v >= vertex_count) return;
    float s[3] = {0.0f, 0.0f, 0.0f};
    for (uint32_t j = vertex_offsets[v]; j < vertex_offsets[v + 1]; ++j) {
        const float* n = face_normals + 3 * size_t(vertex_triangles[j]);
        s[0] += n[0];
        s[1] += n[1];
        s[2] += n[2];
    }
    double x = s[0], y = s[1], z = s[2];
    double len = sqrt(x * x + y * y + z * z);
    float* out = normals + 3 * v;
    if (len > 0 && isfinite(len)) {
        out[0] = float(x / len);
        out[1] = float(y / len);
        out[2] = float(z / len);
    } else {
        out[0] = 0, out[1] = 0, out[2] = 1;
    }
}

unsigned grid_for(size_t count, int block) {
    return unsigned((count + block - 1) / block);
}

}  // namespace

cudaError_t launch_face_normals(const float* positions, const uint32_t* triangles,
                                size_t triangle_count, float* face_normals, int block,
                                cudaStream_t stream) {
    if (triangle_count == 0) return cudaSuccess;
    face_normals_kernel<<<grid_for(triangle_count, block), block, 0, stream>>>(
        positions, triangles, triangle_count, face_normals);
    return cudaGetLastError();
}

cudaError_t launch_vertex_normals(const float* face_normals, const uint32_t* vertex_offsets,
                                  const uint32_t* vertex_triangles, size_t vertex_count,
                                  float* normals, int block, cudaStream_t stream) {
    if (vertex_count == 0) return cudaSuccess;
    vertex_normals_kernel<<<grid_for(vertex_count, block), block, 0, stream>>>(
        face_normals, vertex_offsets, vertex_triangles, vertex_count, normals);
    return cudaGetLastError();
}

}  // namespace kb::cuda

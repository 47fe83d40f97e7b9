#pragma once
// The blend kernel against the machine's own limits, timed with CUDA events in one run: a
// device-to-device copy moving the same bytes (the kernel's target: 0.8 x at 10M vertices,
// docs/cuda.md#targets) and pinned host<->device copies of one frame (the copy-back's
// target). Each figure is the median of `runs` timed runs after at least 200 ms of warm-up
// (clocks ramp up under load). Used by keybake-cuda-bench, keybake bench and
// keybake-gpu-check.
#include <cstddef>

namespace kb {

struct CudaBlendTiming {
    double kernel_ms = 0;      // the bezier2 kernel, 3 keyframes, positions, chunked as a bake
    double kernel_one_ms = 0;  // the same in one launch over all m (what the chunks cost)
    double copy_ms = 0;        // cudaMemcpy device to device of 2 x m x 12 bytes
    double d2h_ms = 0;         // one frame (m x 12 bytes) device -> pinned host
    double h2d_ms = 0;         // one frame pinned host -> device
    double traffic_bytes = 0;  // what kernel and copy move: 3 reads + 1 write of m x 12 bytes
    double frame_bytes = 0;    // m x 12
    double kernel_gbs() const { return traffic_bytes / (kernel_ms * 1e-3) * 1e-9; }
    double kernel_one_gbs() const { return traffic_bytes / (kernel_one_ms * 1e-3) * 1e-9; }
    double copy_gbs() const { return traffic_bytes / (copy_ms * 1e-3) * 1e-9; }
    double d2h_gbs() const { return frame_bytes / (d2h_ms * 1e-3) * 1e-9; }
    double h2d_gbs() const { return frame_bytes / (h2d_ms * 1e-3) * 1e-9; }
};

// On device 0 (check probe_cuda_device first). The kernel runs over m vertices in chunks of
// `chunk` vertices (0: one launch over all m), as CudaBackend launches it. Throws
// std::runtime_error naming the CUDA call that failed.
CudaBlendTiming time_cuda_blend(size_t vertices, int runs, int block, size_t chunk = 0);

}  // namespace kb

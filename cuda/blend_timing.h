#pragma once
// The blend kernel against a device-to-device copy moving the same bytes (the kernel should
// reach 0.7 x the copy's bandwidth for m >= 1M: docs/performance.md#targets), timed with CUDA
// events: 10 warm-up runs, then the median of `runs`. Used by keybake-cuda-bench and keybake
// bench.
#include <cstddef>

namespace kb {

struct CudaBlendTiming {
    double kernel_ms = 0;      // the bezier2 kernel, 3 keyframes, positions, one launch
    double copy_ms = 0;        // cudaMemcpy device to device of 2 x m x 12 bytes
    double traffic_bytes = 0;  // what both move: 3 reads + 1 write of m x 12 bytes
    double kernel_gbs() const { return traffic_bytes / (kernel_ms * 1e-3) * 1e-9; }
    double copy_gbs() const { return traffic_bytes / (copy_ms * 1e-3) * 1e-9; }
};

// On device 0 (check probe_cuda_device first). Throws std::runtime_error naming the CUDA
// call that failed.
CudaBlendTiming time_cuda_blend(size_t vertices, int runs, int block);

}  // namespace kb

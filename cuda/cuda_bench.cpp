// keybake-cuda-bench: the blend kernel against a device-to-device copy (the blend should
// reach 0.7 x the copy's bandwidth for m >= 1M: docs/performance.md#targets), timed with CUDA
// events (warm-up, then the median of many runs), and the backend's transfer counters over a
// bake (the keyframes go down once). Exit 3 without a usable device, 1 on a CUDA error.
#include <cuda_runtime_api.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/schemes.h"
#include "core/timeline.h"
#include "cuda/blend_timing.h"
#include "cuda/cuda_backend.h"
#include "cuda/kernels.h"

namespace {

const char* kUsage =
    "Usage: keybake-cuda-bench [--sizes M,M,...] [--runs N] [--block B]\n"
    "Times the bezier2 blend kernel (3 keys, positions) and a device-to-device copy moving\n"
    "the same bytes, then counts a bake's host<->device transfers.\n"
    "\n"
    "  --sizes   vertex counts (default 20000,200000,2000000,10000000)\n"
    "  --runs    timed runs per size, after 10 warm-up runs (default 200)\n"
    "  --block   threads per block (default 256)\n";

void check(cudaError_t e, const char* what) {
    if (e != cudaSuccess)
        throw std::runtime_error(std::string(what) + " failed (" + cudaGetErrorName(e) + ": " +
                                 cudaGetErrorString(e) + ")");
}

void time_kernel(size_t m, int runs, int block) {
    kb::CudaBlendTiming t = kb::time_cuda_blend(m, runs, block);
    std::printf("%10zu %12.2f %12.1f %12.2f %12.1f %8.2f%s\n", m, t.kernel_ms * 1e3, t.kernel_gbs(),
                t.copy_ms * 1e3, t.copy_gbs(), t.kernel_gbs() / t.copy_gbs(),
                m < 1000000 ? "   (m < 1M: caches, not the target)" : "");
}

// A bake of 11 keyframes through the backend: keyframe bytes must not grow with frames.
int count_transfers(int block) {
    const size_t p = 11, m = 200000;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    kb::PoseSet poses;
    for (size_t k = 0; k < p; ++k) {
        kb::Mesh mesh;
        mesh.positions.resize(3 * m);
        for (float& x : mesh.positions) x = d(rng);
        mesh.face_offsets = {0, 3};
        mesh.face_indices = {0, 1, 2};
        kb::add_pose(poses, std::move(mesh), std::to_string(k));
    }
    kb::CudaOptions options;
    options.block = block;
    kb::CudaBackend backend(poses, options);
    kb::CudaTransfers before = backend.transfers();
    kb::Timeline timeline = kb::make_timeline(p, 0, {}, 30);
    std::vector<float> frame(3 * m);
    for (kb::Scheme s : {kb::Scheme::bezier2, kb::Scheme::bezier})
        for (int64_t f = 0; f < timeline.frame_count(); ++f)
            backend.blend(kb::scheme_weights(s, timeline.key_times, timeline.frame_time(f)),
                          frame.data(), nullptr);
    kb::CudaTransfers after = backend.transfers();
    std::printf(
        "\ntransfers, %zu keyframes x %zu vertices, %llu frames (bezier2 + bezier):\n"
        "  keyframes down: %llu bytes in %llu copies before the frames, %llu bytes in %llu "
        "copies after\n"
        "  per frame down: %.1f bytes (weights)   per frame up: %.0f bytes (= m x 12)\n",
        p, m, (unsigned long long)after.frames, (unsigned long long)before.keyframe_bytes,
        (unsigned long long)before.keyframe_copies, (unsigned long long)after.keyframe_bytes,
        (unsigned long long)after.keyframe_copies,
        double(after.frame_bytes_down) / double(after.frames),
        double(after.frame_bytes_up) / double(after.frames));
    bool once = after.keyframe_bytes == before.keyframe_bytes &&
                after.keyframe_bytes == p * m * 12 && after.frame_bytes_down < 256 * after.frames;
    std::printf("  keyframes uploaded once: %s\n", once ? "yes" : "NO");
    return once ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<size_t> sizes = {20000, 200000, 2000000, 10000000};
    int runs = 200, block = 256;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        bool has_value = i + 1 < argc;
        if (a == "--sizes" && has_value) {
            sizes.clear();
            for (char* s = argv[++i]; *s;) {
                sizes.push_back(std::strtoull(s, &s, 10));
                if (*s == ',')
                    ++s;
                else if (*s)
                    return std::fputs(kUsage, stderr), 2;
            }
        } else if (a == "--runs" && has_value) {
            runs = std::max(1, std::atoi(argv[++i]));
        } else if (a == "--block" && has_value) {
            block = std::atoi(argv[++i]);
        } else {
            std::fputs(kUsage, stderr);
            return a == "-h" || a == "--help" ? 0 : 2;
        }
    }
    if (std::string problem = kb::cuda_block_problem(block); !problem.empty()) {
        std::fprintf(stderr, "Error: --block %s\n", problem.c_str());
        return 2;
    }
    kb::CudaDeviceStatus device = kb::probe_cuda_device();
    if (!device.usable) {
        std::fprintf(stderr, "Error: no usable CUDA device: %s\n", device.reason.c_str());
        return 3;
    }
    try {
        cudaDeviceProp prop;
        check(cudaGetDeviceProperties(&prop, 0), "cudaGetDeviceProperties");
        std::printf("%s, sm_%d%d, %d SMs, %.1f GiB, L2 %.0f MiB\n", device.name.c_str(), prop.major,
                    prop.minor, prop.multiProcessorCount,
                    double(prop.totalGlobalMem) / double(1 << 30),
                    double(prop.l2CacheSize) / double(1 << 20));
        std::printf(
            "bezier2 blend kernel (3 reads + 1 write of m x 12 bytes) vs a device-to-device "
            "copy of 2 x m x 12 bytes (the same traffic); block %d; median of %d runs after 10 "
            "warm-up\n",
            block, runs);
        std::printf("%10s %12s %12s %12s %12s %8s\n", "vertices", "kernel_us", "kernel_GB/s",
                    "copy_us", "copy_GB/s", "ratio");
        for (size_t m : sizes) time_kernel(m, runs, block);
        return count_transfers(block);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "Error: CUDA: %s\n", e.what());
        return 1;
    }
}

#include <cstdio>
#include <exception>

#include "bench/bench.h"

#ifdef KEYBAKE_HAS_CUDA
#include "cuda/blend_timing.h"
#include "cuda/cuda_backend.h"
#endif

namespace kb {

void bench_cuda(const BenchOptions& options, std::vector<BenchRow>& rows) {
    BenchRow none;
    none.name = "blend bezier2 (cuda)";
#ifndef KEYBAKE_HAS_CUDA
    (void)options;
    none.note = "skipped: this keybake was built without CUDA";
    rows.push_back(none);
#else
    CudaDeviceStatus device = probe_cuda_device();
    if (!device.usable) {
        none.note = "skipped: " + device.reason;
        rows.push_back(none);
        return;
    }
    std::vector<size_t> sizes = {20000, 200000, 2000000};
    if (!options.quick) sizes.push_back(10000000);
    try {
        for (size_t m : sizes) {
            // Chunked as a bake launches it (docs/cuda.md#data-movement).
            CudaBlendTiming t = time_cuda_blend(m, options.quick ? 50 : 200, 256, size_t(1) << 19);
            BenchRow row;
            char name[64];
            std::snprintf(name, sizeof name, "blend m=%zu%s bezier2 (cuda)",
                          m >= 1000000 ? m / 1000000 : m / 1000, m >= 1000000 ? "M" : "k");
            row.name = name;
            row.value = t.kernel_gbs();
            row.unit = "GB/s";
            row.limit = t.copy_gbs();
            row.limit_name = "device copy";
            row.target = m >= 10000000 ? 0.8 : 0;  // judged beyond L2 only (docs/cuda.md)
            char note[160];
            std::snprintf(note, sizeof note, "%.1f us/frame kernel, %s", t.kernel_ms * 1e3,
                          device.name.c_str());
            row.note = note;
            rows.push_back(row);
        }
    } catch (const std::exception& e) {
        none.note = std::string("failed: ") + e.what();
        rows.push_back(none);
    }
#endif
}

}  // namespace kb

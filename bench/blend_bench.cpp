#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/timing.h"
#include "core/backend.h"
#include "core/thread_pool.h"

namespace kb {

namespace {

using bench::key_name;

// STREAM triad a = b + s c over n floats, split like the blend.
void triad(ThreadPool& pool, float* a, const float* b, const float* c, size_t n) {
    size_t chunk = std::max<size_t>(size_t(1) << 16, n / size_t(4 * pool.thread_count()) + 1);
    size_t tasks = (n + chunk - 1) / chunk;
    pool.run(tasks, [&](size_t t) {
        size_t end = std::min(n, (t + 1) * chunk);
        for (size_t i = t * chunk; i < end; ++i) a[i] = b[i] + 3.0f * c[i];
    });
}

}  // namespace

void bench_blend(ThreadPool& pool, const BenchOptions& options, std::vector<BenchRow>& rows) {
    std::vector<size_t> sizes = {20000, 200000, 2000000};
    if (!options.quick) sizes.push_back(10000000);
    for (size_t m : sizes) {
        // Three keyframes (bezier2 reads 3 arrays and writes 1 per frame), touched up front.
        PoseSet poses;
        for (int k = 0; k < 3; ++k) {
            Mesh mesh;
            mesh.positions.resize(3 * m);
            for (size_t i = 0; i < mesh.positions.size(); ++i)
                mesh.positions[i] = float(std::sin(double(i) * 0.001 + k));
            add_pose(poses, std::move(mesh), key_name(k));
        }
        const size_t n = 3 * m;
        std::vector<float> out(n, 0.0f);
        auto backend = make_cpu_backend(poses, pool);
        std::vector<KeyWeight> w = {{0, 0.25}, {1, 0.5}, {2, 0.25}};
        // Enough repetitions for ~0.1 s (quick) / ~0.3 s of work per measurement.
        double bytes_blend = 4.0 * double(n) * 4.0;
        double bytes_triad = 3.0 * double(n) * 4.0;
        int reps = int(std::clamp((options.quick ? 1e9 : 4e9) / bytes_blend, 5.0, 2000.0));
        backend->blend(w, out.data(), nullptr);  // warm up
        double t_blend = best_seconds(reps, [&] { backend->blend(w, out.data(), nullptr); });
        triad(pool, out.data(), poses.positions[0].data(), poses.positions[1].data(), n);
        double t_triad = best_seconds(reps, [&] {
            triad(pool, out.data(), poses.positions[0].data(), poses.positions[1].data(), n);
        });
        BenchRow row;
        char name[64];
        std::snprintf(name, sizeof name, "blend m=%zu%s bezier2 (cpu)",
                      m >= 1000000 ? m / 1000000 : m / 1000, m >= 1000000 ? "M" : "k");
        row.name = name;
        row.value = bytes_blend / t_blend * 1e-9;
        row.unit = "GB/s";
        row.limit = bytes_triad / t_triad * 1e-9;
        row.limit_name = "STREAM triad";
        row.target = m >= 200000 ? 0.7 : 0;
        char note[96];
        std::snprintf(note, sizeof note, "%.3f ms/frame, %d threads", t_blend * 1e3,
                      pool.thread_count());
        row.note = note;
        rows.push_back(row);
    }
}

}  // namespace kb

#include <algorithm>
#include <stdexcept>

#include "core/backend.h"
#include "core/blend.h"
#include "core/thread_pool.h"

namespace kb {

namespace {

template <int N>
void blend_fixed_range(const float* const* keys, const float* weights, float* __restrict out,
                       size_t begin, size_t end) {
    const float* k[N];
    float w[N];
    for (int j = 0; j < N; ++j) k[j] = keys[j], w[j] = weights[j];
    for (size_t i = begin; i < end; ++i) out[i] = blend_fixed<N>(k, w, i);
}

class CpuBackend final : public Backend {
public:
    CpuBackend(const PoseSet& poses, ThreadPool& pool) : poses_(poses), pool_(pool) {}

    std::string name() const override { return "cpu"; }

    void blend(const std::vector<KeyWeight>& weights, float* positions, float* colors) override {
        blend_arrays(false, weights, positions);
        if (colors && poses_.blends_colors()) blend_arrays(true, weights, colors);
    }

    void use_keys(const KeyFrames* keys) override { window_ = keys; }

private:
    void blend_arrays(bool colors, const std::vector<KeyWeight>& weights, float* out) {
        if (poses_.streamed() && !window_)
            throw std::logic_error("CpuBackend: a streamed pose set blends through a KeyWindow");
        keys_.clear();
        w_.clear();
        for (const KeyWeight& kw : weights) {
            keys_.push_back(window_
                                ? (colors ? window_->colors(kw.key) : window_->positions(kw.key))
                            : colors ? poses_.colors[kw.key].data()
                                     : poses_.positions[kw.key].data());
            w_.push_back(float(kw.weight));
        }
        size_t n = poses_.vertex_count() * (colors ? 4 : 3);
        // Chunks of at least 64k floats (256 KiB) so small meshes do not pay for threads.
        size_t chunk = std::max<size_t>(size_t(1) << 16, n / size_t(4 * pool_.thread_count()) + 1);
        chunk = (chunk + 15) & ~size_t(15);
        size_t tasks = (n + chunk - 1) / chunk;
        pool_.run(tasks, [&](size_t t) {
            blend_range(keys_.data(), w_.data(), int(w_.size()), out, t * chunk,
                        std::min(n, (t + 1) * chunk));
        });
    }

    const PoseSet& poses_;
    ThreadPool& pool_;
    const KeyFrames* window_ = nullptr;
    std::vector<const float*> keys_;
    std::vector<float> w_;
};

}  // namespace

void blend_range(const float* const* keys, const float* weights, int count, float* out,
                 size_t begin, size_t end) {
    switch (count) {
        case 1:
            return blend_fixed_range<1>(keys, weights, out, begin, end);
        case 2:
            return blend_fixed_range<2>(keys, weights, out, begin, end);
        case 3:
            return blend_fixed_range<3>(keys, weights, out, begin, end);
        case 4:
            return blend_fixed_range<4>(keys, weights, out, begin, end);
        default:
            for (size_t i = begin; i < end; ++i) out[i] = blend_any(keys, weights, count, i);
    }
}

std::unique_ptr<Backend> make_cpu_backend(const PoseSet& poses, ThreadPool& pool) {
    return std::make_unique<CpuBackend>(poses, pool);
}

}  // namespace kb

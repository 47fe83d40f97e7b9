#include "core/bake.h"

#include <chrono>
#include <future>

namespace kb {

namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

BakeTimings bake(const BakeContext& context, Backend& backend, FrameSink& sink,
                 const BakeHooks& hooks) {
    using clock = std::chrono::steady_clock;
    const PoseSet& poses = context.poses;
    const bool blend = sink.needs_positions();
    const size_t m = poses.vertex_count();

    // Two buffers: frame f is blended into slot f % 2 while the sink writes slot (f-1) % 2.
    struct Slot {
        std::vector<float> positions, colors;
        std::vector<KeyWeight> weights;
    };
    Slot slots[2];
    if (blend)
        for (Slot& s : slots) {
            s.positions.resize(3 * m);
            if (poses.blends_colors()) s.colors.resize(4 * m);
        }

    BakeTimings timings;
    sink.begin(context);
    std::future<double> pending;  // the write in flight; returns its seconds
    auto wait_pending = [&] {
        if (pending.valid()) timings.write += pending.get();
    };

    const int64_t total = context.range.count();
    try {
        for (int64_t f = context.range.first; f < context.range.last; ++f) {
            if (hooks.cancel && hooks.cancel->load()) throw Cancelled{hooks.cancel->load()};
            Slot& slot = slots[f % 2];
            double t = context.timeline.frame_time(f);
            slot.weights = scheme_weights(context.scheme, context.timeline.key_times, t);
            auto start = clock::now();
            if (blend) backend.blend(slot.weights, slot.positions.data(), slot.colors.data());
            timings.blend += seconds_since(start);

            wait_pending();
            const float* colors = !blend                  ? nullptr
                                  : poses.blends_colors() ? slot.colors.data()
                                  : poses.has_colors()    ? poses.colors[0].data()
                                                          : nullptr;
            pending = std::async(std::launch::async, [&sink, &slot, f, t, blend, colors] {
                auto write_start = clock::now();
                sink.write_frame(
                    Frame{f, t, slot.weights, blend ? slot.positions.data() : nullptr, colors});
                return seconds_since(write_start);
            });
            if (hooks.progress) hooks.progress(f - context.range.first, total);
        }
        wait_pending();
    } catch (...) {
        // Never leave the writer running on buffers that are about to go away.
        if (pending.valid()) pending.wait();
        throw;
    }
    auto finish_start = clock::now();
    sink.finish();
    timings.write += seconds_since(finish_start);
    if (hooks.progress) hooks.progress(total, total);
    return timings;
}

}  // namespace kb

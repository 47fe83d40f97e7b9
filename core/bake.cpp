#include "core/bake.h"

#include <optional>
#include <utility>

#include "core/key_window.h"
#include "core/stopwatch.h"
#include "core/worker_thread.h"

namespace kb {

FrameWeights frame_weights(const BakeContext& context, int64_t f) {
    if (context.frame_at) return context.frame_at(f);
    double t = context.timeline.frame_time(f);
    return {t, scheme_weights(context.scheme, context.timeline.key_times, t)};
}

std::vector<KeyUse> key_uses(const BakeContext& context) {
    return key_uses(context, context.poses.keyframe_count());
}

std::vector<KeyUse> key_uses(const BakeContext& context, size_t keys) {
    std::vector<KeyUse> uses(keys);
    // A keyframe's frames are one span while the frame times go forward. Where they go back
    // (a turntable's animation starting again), a keyframe not used by the frame just before
    // starts a new span: dropped after the last pass's frames, read again for the next one,
    // so that a looping sequence is held a window at a time too.
    int64_t previous = -1, went_back = -1;  // the last frame taken, the last that went back
    double previous_time = 0;
    for (int64_t f = context.range.first; f < context.range.last; ++f) {
        if (context.skip && context.skip(f)) continue;
        const FrameWeights frame = frame_weights(context, f);
        if (previous >= 0 && frame.time < previous_time) went_back = f;
        for (const KeyWeight& kw : frame.weights) {
            KeyUse& u = uses.at(kw.key);
            if (u.first < 0) {
                u.first = f;
                u.spans.push_back({f, f});
            } else if (u.last != previous && went_back > u.last) {
                u.spans.push_back({f, f});
            } else {
                u.spans.back()[1] = f;
            }
            u.last = f;
        }
        previous = f;
        previous_time = frame.time;
    }
    return uses;
}

BakeTimings bake(const BakeContext& context, Backend& backend, FrameSink& sink,
                 const BakeHooks& hooks) {
    const PoseSet& poses = context.poses;
    const bool blend = sink.needs_positions();
    const size_t m = poses.vertex_count();

    // Two blend buffers: the sink reads `latest` (the last frame handed over) while the next
    // frame is blended into the other one. A frame that repeats the weights of `latest`
    // reuses it. Each frame handed to the writer has its own slot of weights, alternating.
    std::vector<float> positions[2], colors[2];
    if (blend)
        for (int b = 0; b < 2; ++b) {
            positions[b].resize(3 * m);
            if (poses.blends_colors()) colors[b].resize(4 * m);
        }
    // The backend may pin the buffers for the bake (released before they are freed; while
    // unwinding from an error too, which is the one reported).
    struct FrameBuffersInUse {
        Backend& backend;
        ~FrameBuffersInUse() {
            try {
                backend.use_frame_buffers({});
            } catch (...) {
            }
        }
    };
    std::optional<FrameBuffersInUse> in_use;
    if (blend) {
        std::vector<HostBuffer> buffers;
        for (auto* group : {&positions, &colors})
            for (std::vector<float>& b : *group)
                if (!b.empty()) buffers.push_back({b.data(), b.size()});
        backend.use_frame_buffers(buffers);
        in_use.emplace(FrameBuffersInUse{backend});
    }
    // A streamed set: the keyframes each frame uses, then the window that holds them.
    std::optional<KeyWindow> window;
    if (blend && poses.streamed()) window.emplace(poses, backend, key_uses(context));
    FrameWeights frames[2];
    int slot = 0, latest = -1;
    std::vector<KeyWeight> latest_weights;

    BakeTimings timings;
    sink.begin(context);
    std::optional<WorkerThread> writer;  // after the buffers: destroyed (joined) before them
    if (blend) writer.emplace();

    const int64_t total = context.range.count();
    for (int64_t f = context.range.first; f < context.range.last; ++f) {
        if (hooks.cancel && hooks.cancel->load()) throw Cancelled{hooks.cancel->load()};
        if (context.skip && context.skip(f)) continue;
        FrameWeights& frame = frames[slot];
        slot ^= 1;  // the write in flight (if any) holds the other slot
        frame = frame_weights(context, f);
        if (!blend) {
            auto start = std::chrono::steady_clock::now();
            sink.write_frame(Frame{f, frame.time, frame.weights, nullptr, nullptr});
            timings.write += seconds_since(start);
        } else {
            if (latest < 0 || !same_weights(frame.weights, latest_weights)) {
                int next = latest < 0 ? 0 : 1 - latest;
                auto start = std::chrono::steady_clock::now();
                if (window) window->enter(f, frame.weights);
                backend.blend(frame.weights, positions[next].data(),
                              colors[next].empty() ? nullptr : colors[next].data());
                timings.blend += seconds_since(start);
                latest = next;
                latest_weights = frame.weights;
            }
            const float* p = positions[latest].data();
            const float* c = poses.frame_colors(colors[latest].data());
            writer->start([&sink, &frame, f, p, c] {
                sink.write_frame(Frame{f, frame.time, frame.weights, p, c});
            });
        }
        if (hooks.progress) hooks.progress(f - context.range.first, total);
    }
    if (writer) {
        writer->wait();
        timings.write += writer->seconds();
    }
    if (window) timings.keys_read = window->reads(), timings.keys_peak = window->peak();
    auto finish_start = std::chrono::steady_clock::now();
    sink.finish();
    timings.write += seconds_since(finish_start);
    if (hooks.progress) hooks.progress(total, total);
    return timings;
}

}  // namespace kb

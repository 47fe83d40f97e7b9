#include "core/bake.h"

#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "core/stopwatch.h"

namespace kb {

namespace {

// One thread for the whole bake that runs the sink's writes, one at a time, while the loop
// blends the next frame. Destroying it waits for the write in flight.
class WriteThread {
public:
    WriteThread() : thread_([this] { run(); }) {}
    ~WriteThread() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        changed_.notify_all();
        thread_.join();
    }

    // Waits for the previous write (rethrowing its error), then starts `job`.
    void start(std::function<void()> job) {
        wait();
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = std::move(job);
        busy_ = true;
        changed_.notify_all();
    }

    // Waits for the write in flight; rethrows its error.
    void wait() {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return !busy_; });
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    }

    double seconds() const { return seconds_; }  // in the writes so far (after wait())

private:
    void run() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            changed_.wait(lock, [this] { return job_ || stop_; });
            if (!job_) return;
            std::function<void()> job = std::move(job_);
            job_ = nullptr;
            lock.unlock();
            auto start = std::chrono::steady_clock::now();
            std::exception_ptr error;
            try {
                job();
            } catch (...) {
                error = std::current_exception();
            }
            lock.lock();
            seconds_ += seconds_since(start);
            error_ = error;
            busy_ = false;
            changed_.notify_all();
        }
    }

    std::mutex mutex_;
    std::condition_variable changed_;
    std::function<void()> job_;
    bool busy_ = false, stop_ = false;
    std::exception_ptr error_;
    double seconds_ = 0;
    std::thread thread_;  // last: starts once the state above exists
};

}  // namespace

FrameWeights frame_weights(const BakeContext& context, int64_t f) {
    if (context.frame_at) return context.frame_at(f);
    double t = context.timeline.frame_time(f);
    return {t, scheme_weights(context.scheme, context.timeline.key_times, t)};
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
    // The backend may pin the buffers for the bake (released before they are freed).
    struct FrameBuffersInUse {
        Backend& backend;
        ~FrameBuffersInUse() { backend.use_frame_buffers({}); }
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
    FrameWeights frames[2];
    int slot = 0, latest = -1;
    std::vector<KeyWeight> latest_weights;

    BakeTimings timings;
    sink.begin(context);
    std::optional<WriteThread> writer;  // after the buffers: destroyed (joined) before them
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
    auto finish_start = std::chrono::steady_clock::now();
    sink.finish();
    timings.write += seconds_since(finish_start);
    if (hooks.progress) hooks.progress(total, total);
    return timings;
}

}  // namespace kb

#include "render/render_sink.h"

#include <chrono>

#include "core/stopwatch.h"

namespace kb {

RenderSink::RenderSink(MeshRenderer& renderer, const Framing& framing, const ViewSettings& view,
                       const DrawStyle& style, FrameEncoder& encoder, int64_t orbit_frames)
    : renderer_(renderer),
      framing_(framing),
      view_(view),
      style_(style),
      encoder_(encoder),
      orbit_frames_(orbit_frames) {}

void RenderSink::write_frame(const Frame& frame) {
    auto start = std::chrono::steady_clock::now();
    double orbit = orbit_frames_ > 0 ? 360.0 * double(frame.index) / double(orbit_frames_) : 0;
    Camera camera = camera_for(framing_, view_, orbit);
    Image image = encoder_.spare_image();
    renderer_.render(frame.positions, frame.colors, camera, style_, image);
    if (overlay_) overlay_(frame, image);
    render_seconds_ += seconds_since(start);
    encoder_.submit(frame.index, std::move(image));
}

namespace {

// Grows a box over the frames the bake loop hands it.
class BoundsSink final : public FrameSink {
public:
    explicit BoundsSink(size_t vertices) : m_(vertices) {}
    void write_frame(const Frame& frame) override {
        if (!first_ && same_weights(frame.weights, last_)) return;  // the same frame again
        grow_bounds(bounds_, mesh_bounds(frame.positions, m_), first_);
        last_ = frame.weights;
    }
    Bounds bounds() const { return bounds_; }

private:
    size_t m_;
    Bounds bounds_;
    bool first_ = true;
    std::vector<KeyWeight> last_;
};

}  // namespace

Bounds bounds_over_frames(Backend& backend, const BakeContext& context, FrameRange range,
                          const std::atomic<int>* cancel, BakeTimings* timings) {
    BakeContext frames = context;
    frames.range = range;
    frames.skip = {};
    BoundsSink sink(context.poses.vertex_count());
    BakeHooks hooks;
    hooks.cancel = cancel;
    BakeTimings t = bake(frames, backend, sink, hooks);
    if (timings) *timings = t;
    return sink.bounds();
}

}  // namespace kb

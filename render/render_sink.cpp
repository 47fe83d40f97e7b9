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

Bounds bounds_over_frames(Backend& backend, const BakeContext& context, FrameRange range,
                          const std::atomic<int>* cancel) {
    const PoseSet& poses = context.poses;
    const size_t m = poses.vertex_count();
    std::vector<float> positions(3 * m), colors(poses.blends_colors() ? 4 * m : 0);
    Bounds all;
    bool first = true;
    std::vector<KeyWeight> last;
    for (int64_t f = range.first; f < range.last; ++f) {
        if (cancel && cancel->load()) throw Cancelled{cancel->load()};
        std::vector<KeyWeight> w = frame_weights(context, f).weights;
        if (f > range.first && same_weights(w, last)) continue;
        backend.blend(w, positions.data(), colors.empty() ? nullptr : colors.data());
        grow_bounds(all, mesh_bounds(positions.data(), m), first);
        last = std::move(w);
    }
    return all;
}

}  // namespace kb

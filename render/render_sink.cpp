#include "render/render_sink.h"

#include <chrono>

namespace kb {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool same_weights(const std::vector<KeyWeight>& a, const std::vector<KeyWeight>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].key != b[i].key || a[i].weight != b[i].weight) return false;
    return true;
}

const float* frame_colors(const PoseSet& poses, const std::vector<float>& blended) {
    if (poses.blends_colors()) return blended.data();
    return poses.has_colors() ? poses.colors[0].data() : nullptr;
}

}  // namespace

RenderSink::RenderSink(MeshRenderer& renderer, const Framing& framing, const ViewSettings& view,
                       const DrawStyle& style, FrameWriter& writer, int64_t orbit_frames)
    : renderer_(renderer),
      framing_(framing),
      view_(view),
      style_(style),
      writer_(writer),
      orbit_frames_(orbit_frames) {}

void RenderSink::write_frame(const Frame& frame) {
    auto start = std::chrono::steady_clock::now();
    double orbit = orbit_frames_ > 0 ? 360.0 * double(frame.index) / double(orbit_frames_) : 0;
    Camera camera = camera_for(framing_, view_, orbit);
    Image image = writer_.spare_image();
    renderer_.render(frame.positions, frame.colors, camera, style_, image);
    render_seconds_ += seconds_since(start);
    writer_.submit(frame.index, std::move(image));
}

Bounds bounds_over_frames(Backend& backend, const PoseSet& poses, FrameRange range,
                          const std::function<std::vector<KeyWeight>(int64_t)>& weights_of,
                          const std::atomic<int>* cancel) {
    const size_t m = poses.vertex_count();
    std::vector<float> positions(3 * m), colors(poses.blends_colors() ? 4 * m : 0);
    Bounds all;
    bool first = true;
    std::vector<KeyWeight> last;
    for (int64_t f = range.first; f < range.last; ++f) {
        if (cancel && cancel->load()) throw Cancelled{cancel->load()};
        std::vector<KeyWeight> w = weights_of(f);
        if (f > range.first && same_weights(w, last)) continue;
        backend.blend(w, positions.data(), colors.empty() ? nullptr : colors.data());
        grow_bounds(all, mesh_bounds(positions.data(), m), first);
        last = std::move(w);
    }
    return all;
}

BakeTimings drive_frames(const PoseSet& poses, Backend& backend, FrameSink& sink, FrameRange range,
                         const std::function<std::vector<KeyWeight>(int64_t)>& weights_of,
                         const std::function<double(int64_t)>& time_of, const BakeHooks& hooks) {
    const size_t m = poses.vertex_count();
    std::vector<float> positions(3 * m), colors(poses.blends_colors() ? 4 * m : 0);
    std::vector<KeyWeight> weights;
    BakeTimings timings;
    for (int64_t f = range.first; f < range.last; ++f) {
        if (hooks.cancel && hooks.cancel->load()) throw Cancelled{hooks.cancel->load()};
        std::vector<KeyWeight> w = weights_of(f);
        if (f == range.first || !same_weights(w, weights)) {
            auto start = std::chrono::steady_clock::now();
            backend.blend(w, positions.data(), colors.empty() ? nullptr : colors.data());
            timings.blend += seconds_since(start);
            weights = std::move(w);
        }
        auto start = std::chrono::steady_clock::now();
        sink.write_frame(
            Frame{f, time_of(f), weights, positions.data(), frame_colors(poses, colors)});
        timings.write += seconds_since(start);
        if (hooks.progress) hooks.progress(f - range.first, range.count());
    }
    auto start = std::chrono::steady_clock::now();
    sink.finish();
    timings.write += seconds_since(start);
    if (hooks.progress) hooks.progress(range.count(), range.count());
    return timings;
}

}  // namespace kb

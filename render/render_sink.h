#pragma once
// The renderer as a FrameSink: every frame the bake loop hands over is drawn from one
// fixed framing and queued for encoding, while the loop blends the next one.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/backend.h"
#include "core/bake.h"
#include "core/frame_sink.h"
#include "render/camera.h"
#include "render/frame_encoders.h"
#include "render/mesh_renderer.h"

namespace kb {

class RenderSink final : public FrameSink {
public:
    // orbit_frames > 0: a turntable, frame i seen from the azimuth + 360° i / orbit_frames.
    RenderSink(MeshRenderer& renderer, const Framing& framing, const ViewSettings& view,
               const DrawStyle& style, FrameEncoder& encoder, int64_t orbit_frames = 0);

    void write_frame(const Frame& frame) override;
    void finish() override { encoder_.finish(); }
    std::vector<std::string> outputs() const override { return encoder_.outputs(); }

    double render_seconds() const { return render_seconds_; }  // normals + draw + read back
    // Drawn over every frame after it is rendered (the --label), on the bake's writer thread.
    void set_overlay(std::function<void(const Frame&, Image&)> overlay) {
        overlay_ = std::move(overlay);
    }

private:
    MeshRenderer& renderer_;
    Framing framing_;
    ViewSettings view_;
    DrawStyle style_;
    FrameEncoder& encoder_;
    int64_t orbit_frames_;
    double render_seconds_ = 0;
    std::function<void(const Frame&, Image&)> overlay_;
};

// The bounds of frames [range) of `context` (frame_weights), each blended with the backend
// (cheap next to drawing it) so the camera can be framed once. Consecutive frames with equal
// weights are blended once. `timings`, when given, gets the bake's (the keyframes it read).
Bounds bounds_over_frames(Backend& backend, const BakeContext& context, FrameRange range,
                          const std::atomic<int>* cancel = nullptr, BakeTimings* timings = nullptr);

}  // namespace kb

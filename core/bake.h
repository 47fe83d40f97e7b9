#pragma once
// The bake loop, the one place frames are produced: for each frame, its weights -> backend
// blend -> sink. `bake`, `render` (sequences, turntables, stills) and the render benchmark
// all run it. Frames are streamed through two buffers, so the sink writes frame f on the
// loop's writer thread while frame f+1 is blended; memory does not grow with the frame
// count, and no thread is started per frame.
#include <atomic>
#include <functional>

#include "core/backend.h"
#include "core/frame_sink.h"
#include "core/key_window.h"

namespace kb {

struct BakeTimings {
    double blend = 0;  // seconds spent blending (wall, on the bake thread)
    double write = 0;  // seconds the sink spent in write_frame and finish (its own thread)
    // A streamed pose set: keyframes read (pose 0, held by the set, is not counted) and the
    // most held at once (pose 0 counted when used).
    size_t keys_read = 0, keys_peak = 0;
};

struct BakeHooks {
    const std::atomic<int>* cancel = nullptr;  // non-zero: stop, throw Cancelled{value}
    std::function<void(int64_t done, int64_t total)> progress;
};

// Runs frames context.range through the sink: begin, write_frame for each frame in order,
// finish. For a streamed pose set the keyframes are held by a KeyWindow (core/key_window.h):
// only those the next frames use. A frame's time and weights come from context.frame_at when it is
// set, else from the timeline and the scheme. A frame whose weights equal the previous frame's is
// not blended again (a still, a turntable of one pose). Sinks that do not need positions (glTF) are
// called on this thread and nothing is blended.
BakeTimings bake(const BakeContext& context, Backend& backend, FrameSink& sink,
                 const BakeHooks& hooks = {});

// Frame f of `context` as the bake loop sees it: context.frame_at, or the timeline's time
// and the scheme's weights at it.
FrameWeights frame_weights(const BakeContext& context, int64_t f);

// The frames of context.range (less those context.skip skips) that use each keyframe, in
// spans that start again where the frame times go back (KeyUse::spans).
std::vector<KeyUse> key_uses(const BakeContext& context);
// The same for `keys` keyframes, whatever context.poses holds (before the poses are read).
std::vector<KeyUse> key_uses(const BakeContext& context, size_t keys);

}  // namespace kb

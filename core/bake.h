#pragma once
// The bake loop: for each frame, scheme weights -> backend blend -> sink. Frames are
// streamed through two buffers, so the sink writes frame f while frame f+1 is blended;
// memory does not grow with the frame count.
#include <atomic>
#include <functional>

#include "core/backend.h"
#include "core/frame_sink.h"

namespace kb {

struct BakeTimings {
    double blend = 0;  // seconds spent blending (wall, on the bake thread)
    double write = 0;  // seconds the sink spent in write_frame and finish (its own thread)
};

// Raised when `cancel` becomes true between frames (SIGINT/SIGTERM): outputs not yet
// final are discarded by their owners.
struct Cancelled {
    int signal;
};

struct BakeHooks {
    const std::atomic<int>* cancel = nullptr;  // non-zero: stop, throw Cancelled{value}
    std::function<void(int64_t done, int64_t total)> progress;
};

BakeTimings bake(const BakeContext& context, Backend& backend, FrameSink& sink,
                 const BakeHooks& hooks = {});

}  // namespace kb

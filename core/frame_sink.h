#pragma once
// Consumers of baked frames: the file writers in io/ and the renderer in render/.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/pose_set.h"
#include "core/schemes.h"
#include "core/timeline.h"

namespace kb {

// Raised when a cancel flag becomes non-zero (SIGINT/SIGTERM): between frames (BakeHooks),
// or in a sink's finish() (BakeContext::cancel). Outputs not yet final are discarded by
// their owners.
struct Cancelled {
    int signal;
};

// What frame f shows: its time and the keyframe weights that make it.
struct FrameWeights {
    double time = 0;
    std::vector<KeyWeight> weights;
};

// What every sink may need to know about the whole bake, given once before the frames.
struct BakeContext {
    const PoseSet& poses;
    const Timeline& timeline;
    Scheme scheme;
    FrameRange range;
    // Set for frames that are not the timeline's (turntables, stills): what frame f shows.
    // Empty: frame f is the timeline's, weighted by the scheme.
    std::function<FrameWeights(int64_t)> frame_at = {};
    // Set: frames for which it is true are neither blended nor written (--skip-existing).
    std::function<bool(int64_t)> skip = {};
    // Set: a sink whose finish() does most of the work (glTF reads every keyframe there)
    // stops between its steps when it is non-zero, throwing Cancelled.
    const std::atomic<int>* cancel = nullptr;
};

struct Frame {
    int64_t index;                          // global frame number
    double time;                            // seconds
    const std::vector<KeyWeight>& weights;  // the scheme's weights at `time`
    const float* positions;                 // #V by 3, or null when no sink asked for them
    const float* colors;                    // #V by 4 (blended or pose 0's), or null
};

class FrameSink {
public:
    virtual ~FrameSink() = default;
    // False for sinks that use only the weights (glTF): the bake loop then blends nothing.
    virtual bool needs_positions() const { return true; }
    // True for sinks that commit no file while the poses' later check (PoseSet::later_check)
    // runs, and throw LaterCheckFailed when it fails: a bake into one may be handed a set
    // whose check is not done.
    virtual bool holds_commits() const { return false; }
    virtual void begin(const BakeContext& context) {}
    // Frames arrive in increasing order, one call at a time (not necessarily from the
    // thread that called begin).
    virtual void write_frame(const Frame& frame) = 0;
    // All frames written: make outputs final. Not called when the bake fails.
    virtual void finish() {}
    // The files this sink has made final so far.
    virtual std::vector<std::string> outputs() const { return {}; }
};

}  // namespace kb

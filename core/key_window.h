#pragma once
// The keyframes a bake of a streamed pose set holds (docs/schemes.md#the-keyframe-window):
// the paper's three resident keyframes, for any scheme. The bake loop knows, before its first
// frame, which frames use each keyframe (their weights); the window reads a keyframe when the
// first frame that needs it comes, reads the next one ahead on its worker while the current
// frames are blended, and drops each one after the last frame that needs it. A sequence of
// any length is baked holding the scheme's support (bezier2: 3 keyframes, catmull-rom: 4),
// plus the one read ahead; pose 0 stays in the pose set and is never copied. A looping
// animation (a turntable that plays it several times) holds it a window at a time too: each
// keyframe is dropped after its frames of one pass and read again for the next.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/backend.h"
#include "core/pose_set.h"
#include "core/worker_thread.h"

namespace kb {

// The frames that use keyframe k: the first and the last (frame numbers); first < 0 when no
// frame of the bake does. `spans`, when set, splits [first, last] into the runs the window
// holds the keyframe for, in order: it is dropped after each and read again for the next
// (key_uses starts a run where the frame times go back, a looping animation, and the
// keyframe was not used by the frame before). Unset: one run, [first, last].
struct KeyUse {
    int64_t first = -1, last = -1;
    std::vector<std::array<int64_t, 2>> spans;
};

class KeyWindow final : public KeyFrames {
public:
    // For the streamed set `poses` (which must outlive it), whose keyframe k is used by the
    // frames uses[k]. Hands itself to the backend (use_keys) until destroyed.
    KeyWindow(const PoseSet& poses, Backend& backend, std::vector<KeyUse> uses);
    ~KeyWindow() override;
    KeyWindow(const KeyWindow&) = delete;
    KeyWindow& operator=(const KeyWindow&) = delete;

    // Frame f (frames come in increasing order) is about to be blended with `weights`: drops
    // the keyframes no frame from f on uses, makes those of `weights` resident (waiting for
    // the read ahead, or reading here) and starts reading the next keyframe ahead. Rethrows a
    // read's InputError.
    void enter(int64_t f, const std::vector<KeyWeight>& weights);

    const float* positions(size_t k) const override;
    const float* colors(size_t k) const override;

    size_t reads() const { return reads_; }        // keyframes read so far (pose 0 is not)
    size_t peak() const { return peak_; }          // most keyframes held at once, pose 0 too
    size_t resident() const { return resident_; }  // keyframes held now, pose 0 too
    // Keyframe arrays allocated so far. A dropped keyframe's arrays are kept for the next
    // read, never freed and allocated again: in a heap that keeps what is freed (the
    // renderer's, render/plugin_loader.cpp) a new 2.4 MB block per segment grew a 60-key
    // render slice by 120 MB against 10 keys. At most the window, flat in the key count.
    size_t slots_made() const { return slots_made_; }

private:
    struct Slot {
        std::vector<float> positions, colors;
    };
    // A run of frames [first, last] that use keyframe `key`.
    struct Span {
        size_t key = 0;
        int64_t first = 0, last = 0;
    };
    std::unique_ptr<Slot> take_slot();
    void read_now(size_t k, size_t span);
    void collect_ahead();  // the read ahead has finished: its key becomes resident
    void start_ahead();
    void became_resident(size_t k, size_t span);
    size_t span_at(size_t k, int64_t f) const;  // keyframe k's span that holds frame f
    void drop(size_t k);

    const PoseSet& poses_;
    Backend& backend_;
    std::vector<Span> spans_;                   // every keyframe's, by keyframe, then frame
    std::vector<size_t> first_span_;            // per keyframe: its first in spans_ (p: the end)
    std::vector<std::unique_ptr<Slot>> slots_;  // per keyframe; null: not held
    std::vector<bool> held_;                    // per keyframe (pose 0 has no slot)
    std::vector<size_t> held_for_;              // per keyframe held: the span it was read for
    std::vector<std::unique_ptr<Slot>> spare_;  // dropped slots, reused (never freed)
    std::vector<size_t> by_first_, by_last_;    // the spans in order of first, last frame
    size_t next_first_ = 0, next_last_ = 0;     // positions in them
    int64_t frame_ = -1;                        // the frame entered last
    std::optional<size_t> ahead_;               // the span whose keyframe the worker is reading
    std::unique_ptr<Slot> ahead_slot_;
    size_t reads_ = 0, peak_ = 0, resident_ = 0, slots_made_ = 0;
    WorkerThread worker_;  // last: destroyed (joined) before the slots it may be filling
};

}  // namespace kb

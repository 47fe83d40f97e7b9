#include "core/key_window.h"

#include <gtest/gtest.h>

#include <mutex>
#include <random>
#include <set>

#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

PoseSet random_poses(size_t keys, size_t vertices, bool colors, unsigned seed = 7) {
    return test::random_pose_set(keys, vertices, colors, seed);
}

// Every frame as the sink receives it, and which keyframes the source was asked for.
struct Frames : FrameSink {
    size_t m;
    explicit Frames(size_t vertices) : m(vertices) {}
    std::vector<int64_t> index;
    std::vector<std::vector<float>> positions, colors;
    void write_frame(const Frame& f) override {
        index.push_back(f.index);
        positions.emplace_back(f.positions, f.positions + 3 * m);
        if (f.colors) colors.emplace_back(f.colors, f.colors + 4 * m);
    }
};

// A memory source that records the keyframes read.
class CountingSource final : public KeySource {
public:
    explicit CountingSource(const PoseSet& held) : held_(held) {}
    void read(size_t k, std::span<float> p, std::span<float> c) const override {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            reads.push_back(k);
        }
        read_keyframe(held_, k, p, c);
    }
    mutable std::vector<size_t> reads;

private:
    const PoseSet& held_;
    mutable std::mutex mutex_;
};

PoseSet counted(const PoseSet& held, std::shared_ptr<CountingSource>& source) {
    PoseSet set = stream_from_memory(held);
    source = std::make_shared<CountingSource>(held);
    set.source = source;
    return set;
}

// A streamed set bakes exactly the frames a held one does, for every scheme, over a
// sequence far longer than any window, and holds no more than the scheme's support plus
// the keyframe read ahead.
TEST(KeyWindow, StreamedBakeEqualsHeldForEverySchemeAndStaysWithinTheWindow) {
    const size_t p = 23, m = 50;
    PoseSet held = random_poses(p, m, true);
    ThreadPool pool(2);
    Timeline tl = make_timeline(p, 0, {}, 30);
    for (Scheme scheme : all_schemes()) {
        std::shared_ptr<CountingSource> source;
        PoseSet streamed = counted(held, source);
        ASSERT_TRUE(streamed.streamed());
        ASSERT_EQ(streamed.keyframe_count(), p);
        ASSERT_TRUE(streamed.blends_colors());
        auto a = make_cpu_backend(held, pool);
        auto b = make_cpu_backend(streamed, pool);
        Frames want(m), got(m);
        FrameRange all{0, tl.frame_count()};
        bake(BakeContext{held, tl, scheme, all}, *a, want);
        BakeTimings t = bake(BakeContext{streamed, tl, scheme, all}, *b, got);
        const std::string name = scheme_name(scheme);
        ASSERT_EQ(got.index, want.index) << name;
        EXPECT_EQ(got.positions, want.positions) << name;
        EXPECT_EQ(got.colors, want.colors) << name;
        // Each keyframe but pose 0 (held by the set) read exactly once.
        std::multiset<size_t> reads(source->reads.begin(), source->reads.end());
        EXPECT_EQ(reads.size(), p - 1) << name;
        for (size_t k = 1; k < p; ++k) EXPECT_EQ(reads.count(k), 1u) << name << " key " << k;
        EXPECT_EQ(t.keys_read, p - 1) << name;
        EXPECT_LE(t.keys_peak, scheme_support(scheme, p) + 1) << name;
        EXPECT_GE(t.keys_peak, scheme_support(scheme, p)) << name;
    }
}

// A slice reads only the keyframes its frames use.
TEST(KeyWindow, ASliceReadsOnlyTheKeyframesItsFramesUse) {
    const size_t p = 41, m = 10;
    PoseSet held = random_poses(p, m, false);
    ThreadPool pool(1);
    Timeline tl = make_timeline(p, 0, {}, 30);
    std::shared_ptr<CountingSource> source;
    PoseSet streamed = counted(held, source);
    auto backend = make_cpu_backend(streamed, pool);
    // bezier2 segments are (K_2j, K_2j+1, K_2j+2): a slice inside segment j uses those three.
    const int64_t first = tl.frame_count() / 2, last = first + 3;
    Frames got(m);
    bake(BakeContext{streamed, tl, Scheme::bezier2, {first, last}}, *backend, got);
    std::set<size_t> used;
    for (int64_t f = first; f < last; ++f)
        for (const KeyWeight& kw : scheme_weights(Scheme::bezier2, tl.key_times, tl.frame_time(f)))
            used.insert(kw.key);
    used.erase(0);
    std::set<size_t> reads(source->reads.begin(), source->reads.end());
    EXPECT_EQ(reads, used);
    EXPECT_LE(reads.size(), 4u);
    EXPECT_EQ(source->reads.size(), reads.size()) << "a keyframe read twice";
}

// The window's own bookkeeping: a frame may only use keyframes it has entered, a key is
// dropped after its last frame, and the one read ahead is the next by first use.
TEST(KeyWindow, DropsAfterTheLastUseAndReadsTheNextAhead) {
    PoseSet held = random_poses(6, 4, false);
    std::shared_ptr<CountingSource> source;
    PoseSet streamed = counted(held, source);
    ThreadPool pool(1);
    auto backend = make_cpu_backend(streamed, pool);
    // Frames 0-1 use keys 0,1; frames 2-3 use 1,2; frame 4 uses 5.
    std::vector<KeyUse> uses(6);
    uses[0] = {0, 1, {}}, uses[1] = {0, 3, {}}, uses[2] = {2, 3, {}}, uses[5] = {4, 4, {}};
    KeyWindow w(streamed, *backend, uses);
    w.enter(0, {{0, 0.5}, {1, 0.5}});
    EXPECT_EQ(w.positions(1)[0], held.positions[1][0]);
    w.enter(1, {{0, 0.5}, {1, 0.5}});
    w.enter(2, {{1, 0.5}, {2, 0.5}});
    EXPECT_THROW(w.positions(0), std::logic_error) << "pose 0 dropped after frame 1";
    EXPECT_EQ(w.positions(2)[5], held.positions[2][5]);
    w.enter(4, {{5, 1.0}});
    EXPECT_EQ(w.positions(5)[1], held.positions[5][1]);
    EXPECT_THROW(w.positions(1), std::logic_error);
    EXPECT_EQ(w.resident(), 1u);
    std::vector<size_t> want = {1, 2, 5};
    EXPECT_EQ(source->reads, want) << "keys 3 and 4 are never used, so never read";
    EXPECT_LE(w.peak(), 3u);
}

// A turntable that plays the animation several times (render --turntable N --animate): the
// frame times go back to 0 each pass, and each pass holds the window, not every keyframe
// (reading the keyframes again), with the frames a held set gives.
TEST(KeyWindow, ALoopingAnimationIsHeldAWindowAtATime) {
    const size_t p = 23, m = 30;
    PoseSet held = random_poses(p, m, true);
    ThreadPool pool(2);
    Timeline tl = make_timeline(p, 0, {}, 30);
    const int64_t count = tl.frame_count(), passes = 3;
    for (Scheme scheme : all_schemes()) {
        auto looping = [&](int64_t f) {
            const double t = tl.frame_time(f % count);
            return FrameWeights{t, scheme_weights(scheme, tl.key_times, t)};
        };
        std::shared_ptr<CountingSource> source;
        PoseSet streamed = counted(held, source);
        auto a = make_cpu_backend(held, pool);
        auto b = make_cpu_backend(streamed, pool);
        Frames want(m), got(m);
        const FrameRange all{0, passes * count};
        bake(BakeContext{held, tl, scheme, all, looping}, *a, want);
        BakeTimings t = bake(BakeContext{streamed, tl, scheme, all, looping}, *b, got);
        const std::string name = scheme_name(scheme);
        ASSERT_EQ(got.index, want.index) << name;
        EXPECT_EQ(got.positions, want.positions) << name;
        EXPECT_EQ(got.colors, want.colors) << name;
        if (scheme == Scheme::bezier) {  // every keyframe at once
            EXPECT_LE(t.keys_peak, p) << name;
            continue;
        }
        EXPECT_LE(t.keys_peak, scheme_support(scheme, p) + 1) << name;
        // Each keyframe but pose 0 read once a pass.
        std::multiset<size_t> reads(source->reads.begin(), source->reads.end());
        for (size_t k = 1; k < p; ++k)
            EXPECT_EQ(reads.count(k), size_t(passes)) << name << " key " << k;
        EXPECT_EQ(t.keys_read, size_t(passes) * (p - 1)) << name;
    }
}

// The spans key_uses gives: one per keyframe while the times go forward (frames skipped
// or not), a new one after the times go back for a keyframe the frame before did not use.
TEST(KeyWindow, KeyUsesStartASpanWhereTheTimesGoBack) {
    const size_t p = 9;
    PoseSet none;
    Timeline tl = make_timeline(p, 0, {}, 30);
    const int64_t count = tl.frame_count();
    BakeContext forward{none, tl, Scheme::bezier2, {0, count}};
    forward.skip = [](int64_t f) { return f % 3 == 1; };
    for (const KeyUse& u : key_uses(forward, p)) {
        ASSERT_GE(u.first, 0);
        ASSERT_EQ(u.spans.size(), 1u);
        EXPECT_EQ(u.spans[0][0], u.first);
        EXPECT_EQ(u.spans[0][1], u.last);
    }
    BakeContext loop{none, tl, Scheme::bezier2, {0, 2 * count}};
    loop.frame_at = [&](int64_t f) {
        const double t = tl.frame_time(f % count);
        return FrameWeights{t, scheme_weights(Scheme::bezier2, tl.key_times, t)};
    };
    const std::vector<KeyUse> uses = key_uses(loop, p);
    for (size_t k = 0; k < p; ++k) {
        ASSERT_EQ(uses[k].spans.size(), 2u) << "key " << k;
        // The second pass's span is the first's, a pass later.
        EXPECT_EQ(uses[k].spans[1][0], uses[k].spans[0][0] + count) << "key " << k;
        EXPECT_EQ(uses[k].spans[1][1], uses[k].spans[0][1] + count) << "key " << k;
        EXPECT_EQ(uses[k].first, uses[k].spans[0][0]);
        EXPECT_EQ(uses[k].last, uses[k].spans[1][1]);
    }
}

// Spans given by hand: a keyframe dropped after its first span and read again for its
// second; a span whose frames never come (all repeated) is passed over.
TEST(KeyWindow, AKeyframeIsReadAgainForItsNextSpan) {
    PoseSet held = random_poses(4, 4, false);
    std::shared_ptr<CountingSource> source;
    PoseSet streamed = counted(held, source);
    ThreadPool pool(1);
    auto backend = make_cpu_backend(streamed, pool);
    std::vector<KeyUse> uses(4);
    uses[1] = {0, 5, {{0, 1}, {4, 5}}};
    uses[2] = {2, 3, {}};
    uses[3] = {2, 5, {{2, 2}, {5, 5}}};
    KeyWindow w(streamed, *backend, uses);
    w.enter(0, {{1, 1.0}});
    w.enter(1, {{1, 1.0}});
    w.enter(2, {{2, 0.5}, {3, 0.5}});
    EXPECT_THROW(w.positions(1), std::logic_error) << "key 1 dropped after frame 1";
    w.enter(3, {{2, 1.0}});
    EXPECT_THROW(w.positions(3), std::logic_error) << "key 3 dropped after frame 2";
    w.enter(4, {{1, 1.0}});
    EXPECT_EQ(w.positions(1)[2], held.positions[1][2]);
    w.enter(5, {{1, 0.5}, {3, 0.5}});
    EXPECT_EQ(w.positions(3)[1], held.positions[3][1]);
    std::multiset<size_t> reads(source->reads.begin(), source->reads.end());
    EXPECT_EQ(reads.count(1), 2u);
    EXPECT_EQ(reads.count(2), 1u);
    EXPECT_EQ(reads.count(3), 2u);
    EXPECT_LE(w.peak(), 3u);
    EXPECT_THROW(KeyWindow(streamed, *backend, {{}, {0, 5, {{4, 5}, {0, 1}}}, {}, {}}),
                 std::invalid_argument);
}

// A long sequence allocates keyframe arrays for the window only, once: the dropped ones
// are reused, for every scheme with a bounded support.
TEST(KeyWindow, ReusesTheArraysOfDroppedKeyframes) {
    const size_t p = 40, m = 8;
    PoseSet held = random_poses(p, m, false);
    ThreadPool pool(1);
    Timeline tl = make_timeline(p, 0, {}, 30);
    for (Scheme scheme : all_schemes()) {
        if (scheme == Scheme::bezier) continue;  // every keyframe at once: nothing is dropped
        PoseSet streamed = stream_from_memory(held);
        auto backend = make_cpu_backend(streamed, pool);
        BakeContext context{streamed, tl, scheme, {0, tl.frame_count()}};
        KeyWindow w(streamed, *backend, key_uses(context));
        for (int64_t f = 0; f < tl.frame_count(); ++f)
            w.enter(f, scheme_weights(scheme, tl.key_times, tl.frame_time(f)));
        const std::string name = scheme_name(scheme);
        EXPECT_EQ(w.reads(), p - 1) << name;
        EXPECT_LE(w.slots_made(), scheme_support(scheme, p) + 1) << name;
    }
}

// A read that fails (a pose file that changed) is the bake's error, not a crash.
TEST(KeyWindow, AReadErrorIsTheBakesError) {
    struct Failing final : KeySource {
        void read(size_t k, std::span<float>, std::span<float>) const override {
            throw InputError("pose" + std::to_string(k) + ": vertex count 3 vs 4");
        }
    };
    PoseSet held = random_poses(5, 4, false);
    PoseSet streamed = stream_from_memory(held);
    streamed.source = std::make_shared<Failing>();
    ThreadPool pool(1);
    auto backend = make_cpu_backend(streamed, pool);
    Frames got(4);
    Timeline tl = make_timeline(5, 0, {}, 30);
    try {
        bake(BakeContext{streamed, tl, Scheme::linear, {0, tl.frame_count()}}, *backend, got);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("vertex count"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace kb

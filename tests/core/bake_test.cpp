#include "core/bake.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "core/thread_pool.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

PoseSet random_poses(size_t keys, size_t vertices, bool colors, unsigned seed = 7) {
    return test::random_pose_set(keys, vertices, colors, seed);
}

TEST(BlendRange, MatchesDoubleForEveryKeyCount) {
    const size_t n = 1003;  // not a multiple of any vector width
    PoseSet set = random_poses(9, n / 3 + 1, false);
    for (int count = 1; count <= 9; ++count) {
        std::vector<const float*> keys;
        std::vector<float> w;
        for (int k = 0; k < count; ++k) {
            keys.push_back(set.positions[k].data());
            w.push_back(float(k + 1) / float(count * (count + 1) / 2));
        }
        std::vector<float> out(n, -99.0f);
        blend_range(keys.data(), w.data(), count, out.data(), 1, n);
        EXPECT_EQ(out[0], -99.0f) << "wrote before begin";
        for (size_t i = 1; i < n; ++i) {
            double ref = 0;
            for (int k = 0; k < count; ++k) ref += double(w[k]) * double(keys[k][i]);
            ASSERT_NEAR(out[i], ref, 1e-6) << "count " << count << " i " << i;
        }
    }
}

TEST(CpuBackend, SplitsAcrossThreadsLikeOneThread) {
    PoseSet set = random_poses(4, 200000, true);
    ThreadPool one(1), four(4);
    auto a = make_cpu_backend(set, one);
    auto b = make_cpu_backend(set, four);
    std::vector<KeyWeight> w = {{0, 0.1}, {1, 0.2}, {2, 0.3}, {3, 0.4}};
    std::vector<float> pa(3 * set.vertex_count()), pb(pa.size());
    std::vector<float> ca(4 * set.vertex_count()), cb(ca.size());
    a->blend(w, pa.data(), ca.data());
    b->blend(w, pb.data(), cb.data());
    EXPECT_EQ(pa, pb);
    EXPECT_EQ(ca, cb);
    EXPECT_NEAR(pa[123],
                0.1 * set.positions[0][123] + 0.2 * set.positions[1][123] +
                    0.3 * set.positions[2][123] + 0.4 * set.positions[3][123],
                1e-6);
}

struct CapturingSink : FrameSink {
    std::vector<int64_t> indices;
    std::vector<double> times;
    std::vector<std::vector<float>> positions, colors;
    bool finished = false, begun = false;
    int throw_at = -1;
    void begin(const BakeContext&) override { begun = true; }
    void write_frame(const Frame& f) override {
        if (f.index == throw_at) throw std::runtime_error("disk full");
        indices.push_back(f.index);
        times.push_back(f.time);
        size_t m = 2;
        positions.emplace_back(f.positions, f.positions + 3 * m);
        if (f.colors) colors.emplace_back(f.colors, f.colors + 4 * m);
    }
    void finish() override { finished = true; }
};

TEST(Bake, StreamsEveryFrameOfTheRangeInOrderWithTheSchemeBlend) {
    PoseSet set = random_poses(5, 2, true);
    Timeline tl = make_timeline(5, 0, {}, 30);  // 0.8 s at 30 fps: 25 frames
    ASSERT_EQ(tl.frame_count(), 25);
    ThreadPool pool(2);
    auto backend = make_cpu_backend(set, pool);
    CapturingSink sink;
    FrameRange range{3, 20};
    bake(BakeContext{set, tl, Scheme::bezier2, range}, *backend, sink);
    ASSERT_TRUE(sink.begun && sink.finished);
    ASSERT_EQ(sink.indices.size(), 17u);
    for (size_t i = 0; i < sink.indices.size(); ++i) {
        int64_t f = sink.indices[i];
        EXPECT_EQ(f, 3 + int64_t(i));
        double t = f / 30.0;
        EXPECT_DOUBLE_EQ(sink.times[i], t);
        // bezier2 by hand: segment (K0,K1,K2) on [0,0.4], (K2,K3,K4) on [0.4,0.8].
        int j = t < 0.4 ? 0 : 1;
        double u = (t - 0.4 * j) / 0.4;
        for (int c = 0; c < 6; ++c) {
            double ref = (1 - u) * (1 - u) * set.positions[2 * j][c] +
                         2 * u * (1 - u) * set.positions[2 * j + 1][c] +
                         u * u * set.positions[2 * j + 2][c];
            EXPECT_NEAR(sink.positions[i][c], ref, 1e-6) << "frame " << f;
        }
        ASSERT_EQ(sink.colors.size(), sink.indices.size()) << "colours are blended";
    }
}

TEST(Bake, WriterErrorStopsTheBakeWithoutFinish) {
    PoseSet set = random_poses(3, 2, false);
    Timeline tl = make_timeline(3, 0, {}, 30);
    ThreadPool pool(1);
    auto backend = make_cpu_backend(set, pool);
    CapturingSink sink;
    sink.throw_at = 4;
    EXPECT_THROW(bake(BakeContext{set, tl, Scheme::linear, {0, tl.frame_count()}}, *backend, sink),
                 std::runtime_error);
    EXPECT_FALSE(sink.finished);
    EXPECT_EQ(sink.indices.size(), 4u);
}

// A backend that fails as a GPU does after a kernel fault: the blend throws, and so does
// every call after it, letting go of the frame buffers included (the error is sticky).
class FaultingBackend final : public Backend {
public:
    std::string name() const override { return "faulting"; }
    void blend(const std::vector<KeyWeight>&, float*, float*) override {
        if (++blends_ == 3) faulted_ = true;
        if (faulted_) throw std::runtime_error("CUDA: the kernel faulted");
    }
    void use_frame_buffers(const std::vector<HostBuffer>&) override {
        if (faulted_) throw std::runtime_error("CUDA: sticky error");
    }
    void use_keys(const KeyFrames*) override {}

private:
    int blends_ = 0;
    bool faulted_ = false;
};

TEST(Bake, ABackendFailureIsTheBakesErrorEvenWhenReleasingItsBuffersFails) {
    PoseSet set = random_poses(3, 2, false);
    Timeline tl = make_timeline(3, 0, {}, 30);
    FaultingBackend backend;
    CapturingSink sink;
    try {
        bake(BakeContext{set, tl, Scheme::linear, {0, tl.frame_count()}}, backend, sink);
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "CUDA: the kernel faulted");
    }
    EXPECT_FALSE(sink.finished);
}

TEST(Bake, CancelIsSeenBetweenFrames) {
    PoseSet set = random_poses(3, 2, false);
    Timeline tl = make_timeline(3, 0, {}, 30);
    ThreadPool pool(1);
    auto backend = make_cpu_backend(set, pool);
    CapturingSink sink;
    std::atomic<int> cancel{0};
    BakeHooks hooks;
    hooks.cancel = &cancel;
    hooks.progress = [&](int64_t done, int64_t) {
        if (done == 2) cancel = 15;
    };
    try {
        bake(BakeContext{set, tl, Scheme::linear, {0, tl.frame_count()}}, *backend, sink, hooks);
        FAIL() << "no Cancelled";
    } catch (const Cancelled& c) {
        EXPECT_EQ(c.signal, 15);
    }
    EXPECT_FALSE(sink.finished);
    EXPECT_LE(sink.indices.size(), 4u);
}

TEST(PoseSet, MismatchNamesTheFileAndHow) {
    PoseSet set = random_poses(2, 4, false);
    Mesh fewer;
    fewer.positions.assign(9, 0.0f);
    try {
        add_pose(set, std::move(fewer), "c.ply");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("c.ply: vertex count 3 vs 4 in pose0"),
                  std::string::npos)
            << e.what();
    }
    Mesh other_face;
    other_face.positions.assign(12, 0.0f);
    other_face.face_offsets = {0, 3};
    other_face.face_indices = {0, 2, 1};
    try {
        add_pose(set, std::move(other_face), "d.ply");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("d.ply: face 0 differs from pose0"), std::string::npos)
            << e.what();
    }
}

TEST(PoseSet, ColoursInSomePosesFallBackToPoseZero) {
    PoseSet set = random_poses(1, 4, true);
    Mesh plain;
    plain.positions.assign(12, 0.0f);
    plain.face_offsets = {0, 3};
    plain.face_indices = {0, 1, 2};
    Mesh coloured = plain;
    coloured.colors.assign(16, 1.0f);
    EXPECT_NE(add_pose(set, std::move(plain), "b.ply"), "");
    EXPECT_EQ(add_pose(set, std::move(coloured), "c.ply"), "");
    EXPECT_TRUE(set.has_colors());
    EXPECT_FALSE(set.blends_colors());
    EXPECT_EQ(set.colors.size(), 1u);
}

}  // namespace
}  // namespace kb

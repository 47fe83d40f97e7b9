// The CUDA backend against the CPU backend (within 1e-6 relative: docs/cuda.md#accuracy),
// its launch and copy-back pipeline at awkward sizes, keyframe residency, and the device
// probe. Tests that need a GPU skip where none is usable (KEYBAKE_REQUIRE_GPU=1: they fail).
#include "cuda/cuda_backend.h"
#include "tests/cuda/need_gpu.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "core/bake.h"
#include "core/thread_pool.h"
#include "core/timeline.h"
#include "samples/figure/figure.h"

namespace kb {
namespace {

PoseSet figure_poses(int keyframes, size_t vertices) {
    FigureOptions o;
    o.keyframes = keyframes;
    o.target_vertices = vertices;
    return make_figure_pose_set(o);
}

PoseSet random_poses(size_t keys, size_t vertices, bool colors, unsigned seed = 11) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(-2.0f, 2.0f);
    PoseSet set;
    for (size_t k = 0; k < keys; ++k) {
        Mesh m;
        m.positions.resize(3 * vertices);
        for (float& x : m.positions) x = d(rng);
        if (colors) {
            m.colors.resize(4 * vertices);
            for (float& c : m.colors) c = 0.5f + 0.25f * d(rng);
        }
        m.face_offsets = {0, 3};
        m.face_indices = {0, 1, 2};
        add_pose(set, std::move(m), "r" + std::to_string(k));
    }
    return set;
}

// |a - b| <= 1e-6 * max(|b|, 1e-3 * the largest |value|): relative, with values near zero
// measured against the data's scale.
void expect_agree(const std::vector<float>& gpu, const std::vector<float>& cpu,
                  const std::string& what) {
    ASSERT_EQ(gpu.size(), cpu.size());
    float scale = 0;
    for (float x : cpu) scale = std::max(scale, std::fabs(x));
    size_t identical = 0;
    for (size_t i = 0; i < cpu.size(); ++i) {
        identical += gpu[i] == cpu[i];
        ASSERT_NEAR(gpu[i], cpu[i], 1e-6f * std::max(std::fabs(cpu[i]), 1e-3f * scale))
            << what << " float " << i;
    }
    // Built with --fmad=false, the GPU rounds as the CPU does: expected bit for bit.
    EXPECT_EQ(identical, cpu.size()) << what << ": within tolerance, but not bit-identical";
}

// Blends every frame of `scheme` on both backends and compares them.
void compare_scheme(const PoseSet& poses, Scheme scheme, CudaBackend& gpu, Backend& cpu,
                    int frame_step = 1) {
    Timeline timeline = make_timeline(poses.keyframe_count(), 0, {}, 30);
    const size_t m = poses.vertex_count();
    std::vector<float> gp(3 * m), cp(3 * m), gc(4 * m), cc(4 * m);
    for (int64_t f = 0; f < timeline.frame_count(); f += frame_step) {
        auto w = scheme_weights(scheme, timeline.key_times, timeline.frame_time(f));
        // A sentinel in both outputs every frame: a copy that stopped after frame 0 (or never
        // wrote the colours) cannot pass on the previous frame's values.
        std::fill(gp.begin(), gp.end(), std::nanf(""));
        std::fill(gc.begin(), gc.end(), std::nanf(""));
        gpu.blend(w, gp.data(), gc.data());
        cpu.blend(w, cp.data(), cc.data());
        std::string what = std::string(scheme_name(scheme)) + " frame " + std::to_string(f);
        expect_agree(gp, cp, what + " positions");
        if (poses.blends_colors()) expect_agree(gc, cc, what + " colours");
        if (testing::Test::HasFailure()) return;
    }
}

TEST(CudaDevice, CountingNeverThrowsAndExplainsAZero) {
    std::string reason;
    int n = cuda_device_count(&reason);
    EXPECT_GE(n, 0);
    if (n == 0) {
        EXPECT_FALSE(reason.empty());
    }
    CudaDeviceStatus s = probe_cuda_device();
    if (s.usable) {
        EXPECT_EQ(s.name.rfind("cuda:0 ", 0), 0u) << s.name;
    } else {
        EXPECT_FALSE(s.reason.empty());
        // No device: the backend says so with UnavailableError (exit 3), not a crash.
        PoseSet poses = random_poses(3, 10, false);
        EXPECT_THROW(CudaBackend backend(poses), UnavailableError);
    }
}

TEST(CudaDevice, BlockSizeRules) {
    for (int ok : {32, 64, 256, 992, 1024}) EXPECT_EQ(cuda_block_problem(ok), "") << ok;
    for (int bad : {0, -32, 16, 33, 100, 1056, 2048}) EXPECT_NE(cuda_block_problem(bad), "") << bad;
}

TEST(CudaBackendGpu, AgreesWithTheCpuForEveryScheme) {
    KB_NEED_GPU();
    PoseSet poses = figure_poses(11, 20000);  // with colours: both arrays are blended
    ThreadPool pool(4);
    auto cpu = make_cpu_backend(poses, pool);
    CudaBackend gpu(poses);
    for (Scheme s : all_schemes()) {
        compare_scheme(poses, s, gpu, *cpu);
        if (HasFailure()) return;
    }
}

// The chunked copy-back (many chunks on both streams) for every scheme over whole
// animations, through the staging buffers and straight into pinned caller buffers.
TEST(CudaBackendGpu, SmallChunksAgreeForEverySchemeStagedAndDirect) {
    KB_NEED_GPU();
    PoseSet poses = figure_poses(7, 30000);
    ThreadPool pool(4);
    auto cpu = make_cpu_backend(poses, pool);
    for (size_t chunk : {size_t(1000), size_t(4099)})
        for (bool direct : {false, true}) {
            CudaOptions o;
            o.chunk_vertices = chunk;
            // The buffers outlive the backend that pins them (a failure returns early).
            const size_t m = poses.vertex_count();
            std::vector<float> gp(3 * m), cp(3 * m), gc(4 * m), cc(4 * m);
            CudaBackend gpu(poses, o);
            if (direct) gpu.use_frame_buffers({{gp.data(), gp.size()}, {gc.data(), gc.size()}});
            Timeline timeline = make_timeline(poses.keyframe_count(), 0, {}, 30);
            for (Scheme scheme : all_schemes())
                for (int64_t f = 0; f < timeline.frame_count(); f += 2) {
                    auto w = scheme_weights(scheme, timeline.key_times, timeline.frame_time(f));
                    std::fill(gp.begin(), gp.end(), std::nanf(""));
                    std::fill(gc.begin(), gc.end(), std::nanf(""));
                    gpu.blend(w, gp.data(), gc.data());
                    cpu->blend(w, cp.data(), cc.data());
                    std::string what = std::string(scheme_name(scheme)) + " frame " +
                                       std::to_string(f) + " chunk " + std::to_string(chunk) +
                                       (direct ? " direct" : " staged");
                    expect_agree(gp, cp, what + " positions");
                    expect_agree(gc, cc, what + " colours");
                    if (HasFailure()) return;
                }
            CudaTransfers t = gpu.transfers();
            EXPECT_EQ(t.direct_frames, direct ? t.frames : 0u)
                << (direct ? "every frame copied straight back" : "every frame staged");
            gpu.use_frame_buffers({});
        }
}

// Weights beyond the keyframe count are refused before the pinned weight buffer overflows.
TEST(CudaBackendGpu, MoreWeightsThanKeyframesIsRefused) {
    KB_NEED_GPU();
    PoseSet poses = random_poses(5, 1000, false);
    CudaBackend gpu(poses);
    std::vector<KeyWeight> w;
    for (uint32_t j = 0; j < 6; ++j) w.push_back({j % 5, 1.0 / 6});
    std::vector<float> out(3 * 1000);
    EXPECT_THROW(gpu.blend(w, out.data(), nullptr), std::invalid_argument);
}

TEST(CudaBackendGpu, AgreesForEveryKeyCountIncludingTheGlobalBezier) {
    KB_NEED_GPU();
    ThreadPool pool(4);
    for (size_t p : {2, 3, 4, 5, 12, 70}) {  // 1..4 weights, then blend_any (p up to 70)
        PoseSet poses = random_poses(p, 3001, true, unsigned(p));
        auto cpu = make_cpu_backend(poses, pool);
        CudaBackend gpu(poses);
        for (Scheme s : {Scheme::bezier, Scheme::catmull_rom, Scheme::bezier2})
            compare_scheme(poses, s, gpu, *cpu, 3);
        if (HasFailure()) return;
    }
}

// Sizes that are not multiples of the block or the chunk, small chunks (many of them, on
// both streams) and every block size class.
TEST(CudaBackendGpu, EveryBlockAndChunkSizeGivesTheSameFrame) {
    KB_NEED_GPU();
    PoseSet poses = random_poses(4, 100003, true);
    ThreadPool pool(4);
    auto cpu = make_cpu_backend(poses, pool);
    std::vector<KeyWeight> w = {{0, 0.125}, {1, 0.5}, {2, -0.25}, {3, 0.625}};
    std::vector<float> cp(3 * 100003), cc(4 * 100003);
    cpu->blend(w, cp.data(), cc.data());
    for (int block : {32, 96, 256, 1024})
        for (size_t chunk : {size_t(3), size_t(4099), size_t(50000), size_t(1) << 19}) {
            if (chunk == 3 && block != 32) continue;  // 33k chunks: once is enough
            CudaOptions o;
            o.block = block;
            o.chunk_vertices = chunk;
            CudaBackend gpu(poses, o);
            std::vector<float> gp(cp.size(), std::nanf("")), gc(cc.size(), std::nanf(""));
            gpu.blend(w, gp.data(), gc.data());
            std::string what = "block " + std::to_string(block) + " chunk " + std::to_string(chunk);
            expect_agree(gp, cp, what);
            expect_agree(gc, cc, what + " colours");
        }
}

TEST(CudaBackendGpu, LargeMeshOverSeveralChunks) {
    KB_NEED_GPU();
    PoseSet poses = random_poses(3, 1300000, false);
    ThreadPool pool;
    auto cpu = make_cpu_backend(poses, pool);
    CudaBackend gpu(poses);
    compare_scheme(poses, Scheme::bezier2, gpu, *cpu, 5);
}

// Keyframes go down once; per frame only the weights do (docs/cuda.md#data-movement).
TEST(CudaBackendGpu, KeyframesAreUploadedOnce) {
    KB_NEED_GPU();
    const size_t p = 11, m = 50000;
    PoseSet poses = random_poses(p, m, true);
    CudaBackend gpu(poses);
    CudaTransfers before = gpu.transfers();
    EXPECT_EQ(before.keyframe_bytes, p * m * (3 + 4) * sizeof(float));
    EXPECT_EQ(before.keyframe_copies, 2 * p);
    Timeline timeline = make_timeline(p, 0, {}, 30);
    std::vector<float> pos(3 * m), col(4 * m);
    for (Scheme s : {Scheme::bezier2, Scheme::bezier})
        for (int64_t f = 0; f < timeline.frame_count(); ++f)
            gpu.blend(scheme_weights(s, timeline.key_times, timeline.frame_time(f)), pos.data(),
                      col.data());
    CudaTransfers after = gpu.transfers();
    EXPECT_EQ(after.keyframe_bytes, before.keyframe_bytes);
    EXPECT_EQ(after.keyframe_copies, before.keyframe_copies);
    EXPECT_EQ(after.frames, uint64_t(2 * timeline.frame_count()));
    // At most 11 keys x (2 pointers + 1 weight), or two parameter blocks, per frame.
    EXPECT_LE(after.frame_bytes_down, after.frames * 256);
    EXPECT_EQ(after.frame_bytes_up, after.frames * m * (3 + 4) * sizeof(float));
}

// A streamed set (the keyframe window): the ring holds only the window's keyframes, each
// uploaded once as it enters, and every frame of a sequence far longer than the window
// agrees with the CPU's from a held set, for every scheme; in one chunk, and in chunks on
// both streams (the second stream reads the ring's keys too) with every upload held back
// 2 ms on its stream (a blend that did not wait for it would read a stale buffer).
TEST(CudaBackendGpu, TheRingOfAStreamedSetAgreesOverASequenceLongerThanTheWindow) {
    KB_NEED_GPU();
    struct Frames : FrameSink {
        std::vector<std::vector<float>> positions, colors;
        size_t m = 0;
        void write_frame(const Frame& f) override {
            positions.emplace_back(f.positions, f.positions + 3 * m);
            colors.emplace_back(f.colors, f.colors + 4 * m);
        }
    };
    PoseSet held = figure_poses(31, 20000);
    PoseSet streamed = stream_from_memory(held);
    ThreadPool pool(4);
    Timeline timeline = make_timeline(held.keyframe_count(), 0, {}, 30);
    for (size_t chunk : {CudaOptions().chunk_vertices, size_t(4099)})
        for (Scheme scheme : all_schemes()) {
            auto cpu = make_cpu_backend(held, pool);
            CudaOptions o;
            o.chunk_vertices = chunk;
            o.upload_delay_us = chunk == 4099 ? 2000 : 0;
            CudaBackend gpu(streamed, o);
            Frames want, got;
            want.m = got.m = held.vertex_count();
            FrameRange all{0, timeline.frame_count()};
            bake(BakeContext{held, timeline, scheme, all}, *cpu, want);
            BakeTimings t = bake(BakeContext{streamed, timeline, scheme, all}, gpu, got);
            ASSERT_EQ(got.positions.size(), want.positions.size());
            for (size_t f = 0; f < want.positions.size(); ++f) {
                std::string what = std::string(scheme_name(scheme)) + " frame " +
                                   std::to_string(f) + " chunk " + std::to_string(chunk);
                expect_agree(got.positions[f], want.positions[f], what + " positions");
                expect_agree(got.colors[f], want.colors[f], what + " colours");
                if (HasFailure()) return;
            }
            CudaTransfers tr = gpu.transfers();
            EXPECT_EQ(tr.keyframe_copies, 2 * held.keyframe_count())
                << "each key once, and colours";
            EXPECT_LE(tr.ring_peak, scheme_support(scheme, held.keyframe_count()) + 1)
                << scheme_name(scheme);
            EXPECT_EQ(t.keys_read, held.keyframe_count() - 1);
        }
}

// A turntable that plays the animation three times (render --turntable N --animate): each
// keyframe leaves the ring after its pass and enters it again for the next, so the ring
// stays within the window; a set without colours (no colour buffers in the ring), against
// the CPU's frames from the held set.
TEST(CudaBackendGpu, ALoopingSequenceStaysWithinTheRing) {
    KB_NEED_GPU();
    struct Frames : FrameSink {
        std::vector<std::vector<float>> positions;
        size_t m = 0;
        void write_frame(const Frame& f) override {
            positions.emplace_back(f.positions, f.positions + 3 * m);
        }
    };
    PoseSet held = random_poses(23, 5000, false);
    PoseSet streamed = stream_from_memory(held);
    ThreadPool pool(4);
    Timeline timeline = make_timeline(held.keyframe_count(), 0, {}, 30);
    const int64_t count = timeline.frame_count();
    for (Scheme scheme : all_schemes()) {
        auto looping = [&](int64_t f) {
            const double t = timeline.frame_time(f % count);
            return FrameWeights{t, scheme_weights(scheme, timeline.key_times, t)};
        };
        auto cpu = make_cpu_backend(held, pool);
        CudaBackend gpu(streamed, CudaOptions());
        Frames want, got;
        want.m = got.m = held.vertex_count();
        FrameRange all{0, 3 * count};
        bake(BakeContext{held, timeline, scheme, all, looping}, *cpu, want);
        bake(BakeContext{streamed, timeline, scheme, all, looping}, gpu, got);
        ASSERT_EQ(got.positions.size(), want.positions.size());
        for (size_t f = 0; f < want.positions.size(); ++f) {
            expect_agree(got.positions[f], want.positions[f],
                         std::string(scheme_name(scheme)) + " frame " + std::to_string(f));
            if (HasFailure()) return;
        }
        EXPECT_LE(gpu.transfers().ring_peak, scheme_support(scheme, held.keyframe_count()) + 1)
            << scheme_name(scheme);
    }
}

TEST(CudaBackendGpu, PosesThatDoNotFitThrowCudaMemoryError) {
    KB_NEED_GPU();
    PoseSet poses = random_poses(3, 100000, false);
    CudaOptions o;
    o.memory_limit = 1 << 20;  // 1 MiB < 3 x 1.2 MB
    try {
        CudaBackend gpu(poses, o);
        FAIL() << "expected CudaMemoryError";
    } catch (const CudaMemoryError& e) {
        EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
    }
}

// A streamed set must fit as its window will hold it (the global bezier's: every
// keyframe), checked before the first frame, where --device auto still falls back.
TEST(CudaBackendGpu, AStreamedSetWhoseWindowDoesNotFitIsRefusedBeforeTheBake) {
    KB_NEED_GPU();
    PoseSet streamed = stream_from_memory(random_poses(20, 100000, false));
    CudaOptions o;
    o.memory_limit = size_t(8) << 20;  // 5 keys of 1.2 MB and the frame fit; 20 do not
    EXPECT_NO_THROW(CudaBackend(streamed, o));
    o.window_keys = 20;
    EXPECT_THROW(CudaBackend(streamed, o), CudaMemoryError);
}

TEST(CudaBackendGpu, BadBlockIsAnInputError) {
    KB_NEED_GPU();
    PoseSet poses = random_poses(2, 10, false);
    CudaOptions o;
    o.block = 100;
    EXPECT_THROW(CudaBackend(poses, o), InputError);
}

}  // namespace
}  // namespace kb

// The blend kernel's body (core/blend.h through cuda/blend_vertex.h) run on the CPU: the
// code each GPU thread runs for its vertex, checked against float64 and against the CPU
// backend's loop. Needs no GPU and no CUDA build.
#include "cuda/blend_vertex.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/backend.h"

namespace kb {
namespace {

struct Keys {
    std::vector<std::vector<float>> arrays;
    std::vector<const float*> pointers;
    std::vector<float> weights;
};

// `count` arrays of `floats` values in [-1, 1] and weights summing to 1 (some negative,
// as catmull-rom and bezier2-through give).
Keys random_keys(int count, size_t floats, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    Keys k;
    double sum = 0;
    for (int j = 0; j < count; ++j) {
        k.arrays.emplace_back(floats);
        for (float& x : k.arrays.back()) x = d(rng);
        float w = j % 3 == 2 ? -0.25f : 0.5f + 0.5f * float(j);
        k.weights.push_back(w);
        sum += w;
    }
    for (float& w : k.weights) w = float(w / sum);
    for (auto& a : k.arrays) k.pointers.push_back(a.data());
    return k;
}

// The kernel's view: thread v blends vertex v's C components.
template <int N, int C>
std::vector<float> run_kernel_body(const Keys& k, size_t vertices) {
    std::vector<float> out(C * vertices, -99.0f);
    for (size_t v = 0; v < vertices; ++v)
        blend_vertex<N, C>(k.pointers.data(), k.weights.data(), v, out.data());
    return out;
}

template <int C>
std::vector<float> run_kernel_body_any(const Keys& k, size_t vertices) {
    std::vector<float> out(C * vertices, -99.0f);
    for (size_t v = 0; v < vertices; ++v)
        blend_vertex_any<C>(k.pointers.data(), k.weights.data(), int(k.weights.size()), v,
                            out.data());
    return out;
}

double reference(const Keys& k, size_t i) {
    double s = 0;
    for (size_t j = 0; j < k.weights.size(); ++j) s += double(k.weights[j]) * k.arrays[j][i];
    return s;
}

// Within float rounding of the float64 sum: a few ulps of the largest term.
void expect_near_reference(const Keys& k, const std::vector<float>& out, const char* what) {
    double bound = 0;
    for (float w : k.weights) bound += std::fabs(w);
    for (size_t i = 0; i < out.size(); ++i)
        ASSERT_NEAR(out[i], reference(k, i), 4 * bound * 6e-8) << what << " float " << i;
}

// The CPU backend's loop (blend_range) gives the same bits as the kernel body.
void expect_same_as_cpu_loop(const Keys& k, const std::vector<float>& out) {
    std::vector<float> cpu(out.size(), -99.0f);
    blend_range(k.pointers.data(), k.weights.data(), int(k.weights.size()), cpu.data(), 0,
                cpu.size());
    ASSERT_EQ(cpu, out);
}

template <int N>
void check_fixed(size_t vertices) {
    Keys p = random_keys(N, 3 * vertices, 100 + N);
    auto pos = run_kernel_body<N, 3>(p, vertices);
    expect_near_reference(p, pos, "positions");
    expect_same_as_cpu_loop(p, pos);
    Keys c = random_keys(N, 4 * vertices, 200 + N);
    auto col = run_kernel_body<N, 4>(c, vertices);
    expect_near_reference(c, col, "colours");
    expect_same_as_cpu_loop(c, col);
}

TEST(BlendKernelBody, FixedKeyCountsMatchDoubleAndTheCpuLoop) {
    const size_t vertices = 1001;  // not a multiple of a block or a vector width
    check_fixed<1>(vertices);
    check_fixed<2>(vertices);
    check_fixed<3>(vertices);
    check_fixed<4>(vertices);
}

TEST(BlendKernelBody, AnyKeyCountMatchesDoubleAndTheCpuLoop) {
    for (int count : {1, 5, 11, 64}) {
        Keys p = random_keys(count, 3 * 257, 300 + count);
        auto pos = run_kernel_body_any<3>(p, 257);
        expect_near_reference(p, pos, "positions");
        expect_same_as_cpu_loop(p, pos);
        Keys c = random_keys(count, 4 * 257, 400 + count);
        auto col = run_kernel_body_any<4>(c, 257);
        expect_near_reference(c, col, "colours");
        expect_same_as_cpu_loop(c, col);
    }
}

TEST(BlendKernelBody, Bezier2WeightsReproduceTheControlPoints) {
    // u = 0, 1/2, 1 on one quadratic segment: (1-u)^2, 2u(1-u), u^2.
    Keys k = random_keys(3, 3 * 10, 5);
    for (float u : {0.0f, 0.5f, 1.0f}) {
        k.weights = {(1 - u) * (1 - u), 2 * u * (1 - u), u * u};
        auto out = run_kernel_body<3, 3>(k, 10);
        for (size_t i = 0; i < out.size(); ++i) {
            double expected =
                u == 0.0f   ? k.arrays[0][i]
                : u == 1.0f ? k.arrays[2][i]
                            : 0.25 * k.arrays[0][i] + 0.5 * k.arrays[1][i] + 0.25 * k.arrays[2][i];
            ASSERT_NEAR(out[i], expected, u == 0.5f ? 1e-6 : 0.0) << "u " << u;
        }
    }
}

TEST(BlendKernelBody, WritesOnlyItsOwnVertex) {
    Keys k = random_keys(2, 3 * 8, 9);
    std::vector<float> out(24, -99.0f);
    blend_vertex<2, 3>(k.pointers.data(), k.weights.data(), 5, out.data());
    for (size_t i = 0; i < out.size(); ++i) {
        if (i >= 15 && i < 18)
            EXPECT_NE(out[i], -99.0f);
        else
            EXPECT_EQ(out[i], -99.0f) << i;
    }
}

// Every product rounded, then every sum: what --fmad=false makes the GPU do. A build whose
// -march has FMA (x86-64-v3, aarch64) contracts w*k + s into one rounding unless core/ is
// built with -ffp-contract=off (core/CMakeLists.txt): this test then fails on such a host.
TEST(BlendBody, NoFusedMultiplyAddOnTheCpu) {
    Keys k = random_keys(3, 30000, 5);
    std::vector<float> out(30000);
    blend_range(k.pointers.data(), k.weights.data(), 3, out.data(), 0, out.size());
    size_t differ = 0;
    for (size_t i = 0; i < out.size(); ++i) {
        volatile float p0 = k.weights[0] * k.arrays[0][i], p1 = k.weights[1] * k.arrays[1][i],
                       p2 = k.weights[2] * k.arrays[2][i];
        volatile float s = p0 + p1;
        volatile float unfused = s + p2;
        differ += out[i] != unfused;
    }
    EXPECT_EQ(differ, 0u) << "the CPU blend fused multiply-adds";
}

}  // namespace
}  // namespace kb

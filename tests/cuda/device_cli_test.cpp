// --device and --cuda-block on the command line (docs/cuda.md#choosing-the-device,
// docs/usage.md#exit-codes): exit 3 with a message that says what is missing when CUDA is
// asked for and unusable, the CPU with a note under auto, and on a GPU machine CUDA output
// equal to CPU output (docs/cuda.md#accuracy). Built with and without CUDA.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/schemes.h"
#include "io/mesh_reader.h"
#include "samples/figure/figure.h"
#include "tests/support/fixtures.h"
#ifdef KEYBAKE_HAS_CUDA
#include <cuda_runtime_api.h>

#include "tests/cuda/need_gpu.h"

// KB_NEED_GPU()'s probe leaves a CUDA context in this process, and the keybake it starts
// needs one of its own: a card in exclusive-process mode gives that only once this one is
// gone.
#define KB_NEED_GPU_FOR_KEYBAKE()                  \
    do {                                           \
        KB_NEED_GPU();                             \
        ASSERT_EQ(cudaDeviceReset(), cudaSuccess); \
    } while (0)
#endif

namespace kb {
namespace {

using test::run_keybake;

// Sets an environment variable (inherited by the keybake child) for one scope.
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        setenv(name, value, 1);
    }
    ~ScopedEnv() {
        if (old_)
            setenv(name_, old_->c_str(), 1);
        else
            unsetenv(name_);
    }

private:
    const char* name_;
    std::optional<std::string> old_;
};

// Five poses of the figure, with colours (so colours are blended too).
std::string figure_dir(const std::string& name, size_t vertices = 600) {
    std::string dir = test::scratch_dir(name);
    FigureOptions o;
    o.keyframes = 5;
    o.target_vertices = vertices;
    auto poses = make_figure_poses(o);
    for (size_t k = 0; k < poses.size(); ++k)
        test::write_test_ply(dir + "/pose_" + std::to_string(k + 1) + ".ply", poses[k]);
    return dir;
}

bool contains(const std::string& s, const std::string& needle) {
    return s.find(needle) != std::string::npos;
}

TEST(DeviceCli, CudaBlockMustBeAMultipleOf32From32To1024) {
    std::string d = figure_dir("dev_block");
    for (const char* bad : {"0", "16", "100", "1056", "2048", "-32"})
        for (const char* device : {"auto", "cpu", "cuda"}) {
            auto r = run_keybake(
                {"bake", d, "-o", d + "/o/f_%d.ply", "--device", device, "--cuda-block", bad});
            EXPECT_EQ(r.code, 2) << bad << " " << device << ": " << r.err;
            EXPECT_TRUE(contains(r.err, "--cuda-block")) << r.err;
        }
    for (const char* good : {"32", "64", "1024"}) {
        auto r = run_keybake({"bake", d, "-o", d + "/o/f_%d.ply", "--cuda-block", good, "-q"});
        EXPECT_EQ(r.code, 0) << good << ": " << r.err;
    }
}

// With every GPU hidden (or none there), --device cuda is exit 3 and says what is missing;
// auto runs on the CPU and says why in --json.
TEST(DeviceCli, CudaWithoutAUsableDeviceIsExit3AndAutoFallsBackToTheCpu) {
    ScopedEnv hide("CUDA_VISIBLE_DEVICES", "");
    std::string d = figure_dir("dev_nogpu");
    auto r = run_keybake({"bake", d, "-o", d + "/o/f_%04d.ply", "--device", "cuda"});
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_EQ(r.err.rfind("Error: --device cuda: ", 0), 0u) << r.err;
#ifdef KEYBAKE_HAS_CUDA
    EXPECT_TRUE(contains(r.err, "no NVIDIA driver found") ||
                contains(r.err, "reports no CUDA device") ||
                contains(r.err, "this keybake needs a driver for CUDA"))
        << r.err;
#else
    EXPECT_TRUE(contains(r.err, "built without the CUDA backend")) << r.err;
#endif
    EXPECT_FALSE(std::filesystem::exists(d + "/o")) << "a refused bake writes nothing";

    auto a = run_keybake({"bake", d, "-o", d + "/o/f_%04d.ply", "--device", "auto", "--json"});
    ASSERT_EQ(a.code, 0) << a.err;
    auto j = nlohmann::json::parse(a.out);
    EXPECT_EQ(j["device"], "cpu");
    std::string note = j["device_note"];
    EXPECT_TRUE(contains(note, "using the CPU")) << note;
#ifdef KEYBAKE_HAS_CUDA
    EXPECT_TRUE(contains(note, "no usable CUDA device")) << note;
#else
    EXPECT_TRUE(contains(note, "built without CUDA")) << note;
#endif
    EXPECT_TRUE(contains(a.err, "on cpu")) << a.err;
}

TEST(DeviceCli, VersionListsTheBackendsBuiltIn) {
    auto v = run_keybake({"--version"});
    ASSERT_EQ(v.code, 0);
#ifdef KEYBAKE_HAS_CUDA
    EXPECT_TRUE(contains(v.out, "backends: cpu, cuda")) << v.out;
#else
    EXPECT_FALSE(contains(v.out, "cuda")) << v.out;
#endif
}

#ifdef KEYBAKE_HAS_CUDA

// Per-frame PLYs from --device cuda and --device cpu agree within 1e-6 relative (of the
// value, or of the largest coordinate for values near 0), for every scheme.
TEST(DeviceCliGpu, CudaFramesEqualCpuFramesForEveryScheme) {
    KB_NEED_GPU_FOR_KEYBAKE();
    std::string d = figure_dir("dev_gpu_schemes", 3000);
    for (const std::string& scheme : scheme_names()) {
        auto run = [&](const char* device, const std::string& prefix) {
            auto r = run_keybake({"bake", d, "-o", d + "/" + prefix + "/f_%03d.ply", "--scheme",
                                  scheme, "--device", device, "--json", "-q"});
            EXPECT_EQ(r.code, 0) << r.err;
            return nlohmann::json::parse(r.out);
        };
        auto g = run("cuda", "gpu_" + scheme);
        auto c = run("cpu", "cpu_" + scheme);
        ASSERT_EQ(g["device"].get<std::string>().rfind("cuda:0 ", 0), 0u) << g.dump();
        ASSERT_EQ(c["device"], "cpu");
        ASSERT_EQ(g["outputs"].size(), c["outputs"].size());
        for (size_t f = 0; f < g["outputs"].size(); ++f) {
            Mesh a = read_mesh(g["outputs"][f]), b = read_mesh(c["outputs"][f]);
            ASSERT_EQ(a.positions.size(), b.positions.size());
            float scale = 0;
            for (float x : b.positions) scale = std::max(scale, std::fabs(x));
            for (size_t i = 0; i < a.positions.size(); ++i) {
                float tol = 1e-6f * std::max(std::fabs(b.positions[i]), scale * 1e-3f);
                ASSERT_NEAR(a.positions[i], b.positions[i], tol)
                    << scheme << " frame " << f << " float " << i;
            }
            ASSERT_EQ(a.colors.size(), b.colors.size());
            for (size_t i = 0; i < a.colors.size(); ++i)
                ASSERT_NEAR(a.colors[i], b.colors[i], 1e-6f) << scheme << " frame " << f;
        }
    }
}

TEST(DeviceCliGpu, AutoUsesTheGpuAndEveryBlockSizeGivesTheSameFrames) {
    KB_NEED_GPU_FOR_KEYBAKE();
    std::string d = figure_dir("dev_gpu_blocks", 5000);
    std::string first;
    for (const char* block : {"256", "32", "96", "1024"}) {
        std::string out = d + "/b" + block + "/f_%02d.ply";
        auto r = run_keybake({"bake", d, "-o", out, "--cuda-block", block, "--json", "-q"});
        ASSERT_EQ(r.code, 0) << r.err;
        auto j = nlohmann::json::parse(r.out);
        EXPECT_EQ(j["device"].get<std::string>().rfind("cuda:0 ", 0), 0u) << j.dump();
        EXPECT_EQ(j["device_note"], "a CUDA device answered");
        std::string bytes = test::read_file(j["outputs"][7]);
        if (first.empty()) first = bytes;
        EXPECT_EQ(bytes, first) << "--cuda-block " << block;
    }
}

// Poses that do not fit in device memory (simulated): exit 3 with cuda, the CPU with auto.
TEST(DeviceCliGpu, PosesThatDoNotFitAreExit3OrTheCpu) {
    KB_NEED_GPU_FOR_KEYBAKE();
    ScopedEnv limit("KEYBAKE_CUDA_MEMORY_LIMIT_MIB", "0");
    std::string d = figure_dir("dev_gpu_fit");
    auto r = run_keybake({"bake", d, "-o", d + "/o/f_%d.ply", "--device", "cuda"});
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_TRUE(contains(r.err, "do not fit")) << r.err;
    auto a = run_keybake({"bake", d, "-o", d + "/o/f_%d.ply", "--json"});
    ASSERT_EQ(a.code, 0) << a.err;
    auto j = nlohmann::json::parse(a.out);
    EXPECT_EQ(j["device"], "cpu");
    EXPECT_TRUE(contains(j["device_note"], "do not fit")) << j.dump();
    EXPECT_TRUE(contains(a.err, "Warning: ")) << a.err;
}

#endif  // KEYBAKE_HAS_CUDA

}  // namespace
}  // namespace kb

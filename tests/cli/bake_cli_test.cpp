// End to end: the keybake binary on a generated character, checked against a float64
// evaluation of the frame times and schemes of docs/schemes.md (#time, #the-schemes).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/options.h"
#include "core/schemes.h"
#include "core/timeline.h"
#include "io/mesh_reader.h"
#include "samples/figure/figure.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

struct PoseDir {
    std::string dir;
    std::vector<Mesh> poses;
};

// 11 poses named pose_1 .. pose_11 (a directory must expand them in natural order).
const PoseDir& figure_dir() {
    static PoseDir d = [] {
        PoseDir p;
        p.dir = test::scratch_dir("cli_figure");
        FigureOptions o;
        o.keyframes = 11;
        o.target_vertices = 1500;
        p.poses = make_figure_poses(o);
        for (size_t k = 0; k < p.poses.size(); ++k)
            test::write_test_ply(p.dir + "/pose_" + std::to_string(k + 1) + ".ply", p.poses[k]);
        return p;
    }();
    return d;
}

double diagonal(const std::vector<Mesh>& poses) {
    double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
    for (const Mesh& m : poses)
        for (size_t i = 0; i < m.positions.size(); ++i) {
            lo[i % 3] = std::min(lo[i % 3], double(m.positions[i]));
            hi[i % 3] = std::max(hi[i % 3], double(m.positions[i]));
        }
    return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

class BakeEveryScheme : public ::testing::TestWithParam<std::string> {};

TEST_P(BakeEveryScheme, EveryFrameEqualsTheFloat64Evaluation) {
    const PoseDir& in = figure_dir();
    std::string scheme = GetParam();
    std::string out = test::scratch_dir("cli_scheme_" + scheme);
    auto r = run_keybake(
        {"bake", in.dir, "-o", out + "/f_%04d.ply", "--scheme", scheme, "--json", "--quiet"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    // 11 keyframes, default duration 2 s, 30 fps: 61 frames.
    ASSERT_EQ(j["frames"], 61);
    EXPECT_EQ(j["first_frame"], 0);
    EXPECT_EQ(j["keyframes"], 11);
    EXPECT_EQ(j["scheme"], scheme);
    // --device auto: the GPU where one answers (the frames must agree all the same).
    const std::string device = j["device"];
    EXPECT_EQ(device.rfind(choose_device("auto").cuda ? "cuda:" : "cpu", 0), 0u) << device;
    EXPECT_EQ(j["outputs"].size(), 61u);
    EXPECT_EQ(j["inputs"][1], in.dir + "/pose_2.ply") << "natural order";

    auto sch = parse_scheme(scheme);
    ASSERT_TRUE(sch);
    std::vector<double> times = uniform_key_times(11, 2.0);
    double tol = 1e-5 * diagonal(in.poses);
    for (int f = 0; f < 61; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "/f_%04d.ply", f);
        ASSERT_EQ(j["outputs"][f], out + name);
        Mesh m = read_mesh(out + name);
        ASSERT_EQ(m.vertex_count(), in.poses[0].vertex_count());
        ASSERT_EQ(m.face_indices, in.poses[0].face_indices);
        auto w = scheme_weights(*sch, times, f / 30.0);
        double worst = 0;
        for (size_t i = 0; i < m.positions.size(); ++i) {
            double ref = 0;
            for (const KeyWeight& kw : w) ref += kw.weight * double(in.poses[kw.key].positions[i]);
            worst = std::max(worst, std::abs(ref - double(m.positions[i])));
        }
        ASSERT_LE(worst, tol) << "frame " << f;
    }
}

INSTANTIATE_TEST_SUITE_P(Schemes, BakeEveryScheme, ::testing::ValuesIn(scheme_names()),
                         [](const auto& param_info) {
                             std::string n = param_info.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });

TEST(BakeCli, FramePiecesTogetherEqualOneRun) {
    const PoseDir& in = figure_dir();
    std::string whole = test::scratch_dir("cli_whole"), parts = test::scratch_dir("cli_parts");
    ASSERT_EQ(run_keybake({"bake", in.dir, "-o", whole + "/f_%04d.ply", "-q"}).code, 0);
    for (const char* range : {":20", "20:45", "45:"})
        ASSERT_EQ(
            run_keybake({"bake", in.dir, "-o", parts + "/f_%04d.ply", "--frames", range, "-q"})
                .code,
            0);
    int count = 0;
    for (const auto& e : fs::directory_iterator(whole)) {
        ++count;
        std::string name = e.path().filename().string();
        ASSERT_EQ(test::read_file(e.path().string()), test::read_file(parts + "/" + name)) << name;
    }
    EXPECT_EQ(count, 61);
    EXPECT_EQ(std::distance(fs::directory_iterator(parts), fs::directory_iterator{}), 61);
}

TEST(BakeCli, FpsDurationAndFramesGiveTheSpecCounts) {
    const PoseDir& in = figure_dir();
    std::string out = test::scratch_dir("cli_counts");
    // 2 s at 68 fps (the paper's run): 137 frames; --frames 130: -> 7 numbered 130..136.
    auto r = run_keybake({"bake", in.dir, "-o", out + "/f_%d.off", "--fps", "68", "--frames",
                          "130:", "--json", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["total_frames"], 137);
    EXPECT_EQ(j["frames"], 7);
    EXPECT_EQ(j["first_frame"], 130);
    EXPECT_TRUE(fs::exists(out + "/f_136.off"));
    EXPECT_FALSE(fs::exists(out + "/f_137.off"));
    // --duration 1 at 24 fps: 25 frames, and the last one is the last keyframe.
    r = run_keybake({"bake", in.dir, "-o", out + "/d_%d.ply", "--duration", "1", "--fps", "24",
                     "--scheme", "linear", "--json", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 25);
    EXPECT_EQ(read_mesh(out + "/d_24.ply").positions, in.poses[10].positions);
}

TEST(BakeCli, ExplicitTimesFromFlagAndFile) {
    const PoseDir& in = figure_dir();
    std::string out = test::scratch_dir("cli_times");
    std::string times = "0,0.1,0.3,0.35,0.5,0.8,0.9,1.0,1.2,1.25,1.5";
    test::write_file(out + "/times.txt",
                     "# seconds\n0\n0.1\n0.3\n0.35\n0.5\n0.8\n0.9\n1.0\n1.2\n"
                     "1.25\n1.5\n");
    auto a = run_keybake({"bake", in.dir, "-o", out + "/a_%d.ply", "--times", times, "--scheme",
                          "catmull-rom", "--json", "-q"});
    auto b = run_keybake({"bake", in.dir, "-o", out + "/b_%d.ply", "--times-file",
                          out + "/times.txt", "--scheme", "catmull-rom", "-q"});
    ASSERT_EQ(a.code, 0) << a.err;
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(nlohmann::json::parse(a.out)["frames"], 46);  // 1.5 s at 30 fps
    // t = 0.3 s is frame 9 and keyframe 2: catmull-rom passes through it.
    EXPECT_EQ(read_mesh(out + "/a_9.ply").positions, in.poses[2].positions);
    EXPECT_EQ(test::read_file(out + "/a_20.ply"), test::read_file(out + "/b_20.ply"));
}

TEST(BakeCli, PeakMemoryDoesNotGrowWithFrameCount) {
    std::string dir = test::scratch_dir("cli_memory");
    FigureOptions o;
    o.keyframes = 5;
    o.target_vertices = 100000;
    auto poses = make_figure_poses(o);
    for (size_t k = 0; k < poses.size(); ++k)
        test::write_test_ply(dir + "/k" + std::to_string(k) + ".ply", poses[k]);
    std::vector<std::string> in;
    for (size_t k = 0; k < poses.size(); ++k) in.push_back(dir + "/k" + std::to_string(k) + ".ply");
    auto run = [&](const char* fps) {
        std::vector<std::string> args = {"bake"};
        args.insert(args.end(), in.begin(), in.end());
        args.insert(args.end(), {"-o", dir + "/cache_" + fps + ".pc2", "--fps", fps, "-q"});
        auto r = run_keybake(args);
        EXPECT_EQ(r.code, 0) << r.err;
        return r.max_rss_kib;
    };
    long small = run("75"), large = run("750");  // 61 vs 601 frames
    EXPECT_LT(std::abs(large - small), 8 * 1024) << small << " KiB vs " << large << " KiB";
}

}  // namespace
}  // namespace kb

namespace kb {
namespace {

// What a reader reads past (here Blender 2.4x's "Created by" header line, taken as a
// comment) is a warning of the command that read it: printed unless -q, listed in --json
// "warnings" (bake: pose 0's, which stand for the poses with its header; info: each pose's),
// never printed behind -q's back.
TEST(BakeCli, ReaderWarningsFollowQuietAndJson) {
    const std::string dir = test::scratch_dir("cli_reader_warnings");
    for (int k = 0; k < 3; ++k)
        test::write_file(dir + "/p" + std::to_string(k) + ".ply",
                         "ply\nformat ascii 1.0\nCreated by Blender 2.49\nelement vertex 4\n"
                         "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n0 0 " +
                             std::to_string(k) + "\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    const std::string warning = dir + "/p0.ply: header line 3: \"Created by Blender 2.49\" is " +
                                "not a PLY keyword, read as a comment";
    test::RunResult r = run_keybake({"bake", dir, "-o", dir + "/q/f_%02d.ply", "-q"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    r = run_keybake({"bake", dir, "-o", dir + "/v/f_%02d.ply"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("Warning: " + warning + "\n"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("p1.ply: header line"), std::string::npos) << r.err;
    r = run_keybake({"bake", dir, "-o", dir + "/j/f_%02d.ply", "--json", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["warnings"], nlohmann::json::array({warning}));
    r = run_keybake({"info", dir, "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json info = nlohmann::json::parse(r.out);
    for (int k = 0; k < 3; ++k) {
        const std::string name = "/p" + std::to_string(k) + ".ply";
        ASSERT_EQ(info["poses"][k]["warnings"].size(), 1u);
        EXPECT_NE(info["poses"][k]["warnings"][0].get<std::string>().find(name + ": header line 3"),
                  std::string::npos);
        EXPECT_NE(r.err.find("Warning: " + dir + name), std::string::npos) << r.err;
    }
}

}  // namespace
}  // namespace kb

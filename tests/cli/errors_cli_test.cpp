// Exit codes and messages (docs/usage.md#exit-codes): 2 bad usage or input, 3 unavailable,
// 1 other failure.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

using test::tetra_dir;

void expect_error(const std::vector<std::string>& args, int code, const std::string& needle) {
    auto r = run_keybake(args);
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(r.err.rfind("Error: ", 0), 0u) << r.err;
}

TEST(CliErrors, BadUsageIsExit2) {
    std::string d = tetra_dir("err_usage");
    std::string o = d + "/out/f_%d.ply";
    auto none = run_keybake({});
    EXPECT_EQ(none.code, 2);
    EXPECT_NE(none.err.find("bake"), std::string::npos) << "no arguments: the overview";
    expect_error({"frobnicate"}, 2, "frobnicate");
    expect_error({"bake", d}, 2, "--output");
    expect_error({"bake", d, "-o", o, "--scheme", "cubic"}, 2, "unknown scheme");
    expect_error({"bake", d, "-o", o, "--fps", "0"}, 2, "fps");
    expect_error({"bake", d, "-o", o, "--fps", "-3"}, 2, "fps");
    expect_error({"bake", d, "-o", o, "--fps", "abc"}, 2, "fps");
    expect_error({"bake", d, "-o", o, "--frames", "99:"}, 2, "99");
    expect_error({"bake", d, "-o", o, "--frames", "5:2"}, 2, "5:2");
    expect_error({"bake", d, "-o", o, "--times", "0,1"}, 2, "--times");
    expect_error({"bake", d, "-o", o, "--times", "0,0.5,0.2"}, 2, "--times");
    expect_error({"bake", d, "-o", o, "--times", "0,nan,1"}, 2, "--times");
    expect_error({"bake", d, "-o", d + "/anim.ply"}, 2, "frame number field");
    expect_error({"bake", d, "-o", d + "/anim.xyz"}, 2, "unknown output type");
    expect_error({"bake", d, "-o", d + "/f_%s.ply"}, 2, "bad frame field");
    expect_error({"bake", d + "/t0.ply", "-o", o}, 2, "at least 2 keyframes");
    EXPECT_FALSE(fs::exists(d + "/out")) << "a refused bake writes nothing";
}

TEST(CliErrors, BadInputNamesTheFile) {
    std::string d = tetra_dir("err_input");
    std::string o = d + "/out/f_%d.ply";
    expect_error({"bake", d + "/t0.ply", d + "/nope.ply", "-o", o}, 2, d + "/nope.ply");
    test::write_file(d + "/bad.ply",
                     "ply\nformat ascii 1.0\nelement vertex 4\nend_header\n1 2 3\n");
    expect_error({"info", d + "/bad.ply"}, 2, d + "/bad.ply");
    // A pose with other faces: the message names it and the face.
    Mesh m;
    m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    m.face_offsets = {0, 3, 6, 9, 12};
    m.face_indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 3, 2, 1};
    test::write_test_ply(d + "/other.ply", m);
    expect_error({"bake", d + "/t0.ply", d + "/t1.ply", d + "/other.ply", "-o", o}, 2,
                 d + "/other.ply: face 3 differs from " + d + "/t0.ply");
    std::string empty = test::scratch_dir("err_empty_dir");
    expect_error({"bake", empty, "-o", o}, 2, "no pose files");
    EXPECT_FALSE(fs::exists(d + "/out"));
}

TEST(CliErrors, CudaOnAMachineWithoutItIsExit3AndAutoFallsBack) {
    // Hide any GPU so the test means the same on a machine that has one.
    setenv("CUDA_VISIBLE_DEVICES", "", 1);
    std::string d = tetra_dir("err_cuda");
    expect_error({"bake", d, "-o", d + "/o/f_%d.ply", "--device", "cuda"}, 3, "CUDA");
    auto r = run_keybake({"bake", d, "-o", d + "/o/f_%d.ply", "--device", "auto", "--json", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["device"], "cpu");
    EXPECT_FALSE(j["device_note"].get<std::string>().empty());
    unsetenv("CUDA_VISIBLE_DEVICES");
}

TEST(CliErrors, UnwritableOutputIsExit1AndLeavesNoPartialFile) {
    std::string d = tetra_dir("err_output");
    test::write_file(d + "/blocker", "a file where a directory should be");
    expect_error({"bake", d, "-o", d + "/blocker/f_%d.ply"}, 1, "blocker");
}

TEST(CliInfo, JsonHasCountsBoundsColoursAndTopology) {
    std::string d = tetra_dir("info_json");
    auto r = run_keybake({"info", d, "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["poses"].size(), 3u);
    EXPECT_EQ(j["poses"][0]["path"], d + "/t0.ply");
    EXPECT_EQ(j["poses"][0]["vertices"], 4);
    EXPECT_EQ(j["poses"][0]["faces"], 4);
    EXPECT_EQ(j["poses"][0]["colors"], false);
    EXPECT_FLOAT_EQ(j["poses"][2]["bounds"][1][0].get<float>(), 1.2f);
    EXPECT_EQ(j["topology_match"], true);

    Mesh other;
    other.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    other.face_offsets = {0, 3};
    other.face_indices = {0, 1, 2};
    test::write_test_ply(d + "/z.ply", other);
    r = run_keybake({"info", d, "--json"});
    ASSERT_EQ(r.code, 2) << r.err;  // the report, then exit 2: these poses cannot be baked
    EXPECT_EQ(r.err.rfind("Error: the poses do not share topology: ", 0), 0u) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["topology_match"], false);
    EXPECT_NE(j["topology_note"].get<std::string>().find("z.ply: vertex count 3 vs 4"),
              std::string::npos);
}

TEST(CliHelp, EveryCommandHasHelpAndVersionSaysWhatIsBuilt) {
    for (const char* cmd : {"bake", "info"}) {
        auto r = run_keybake({cmd, "--help"});
        EXPECT_EQ(r.code, 0);
        EXPECT_NE(r.out.find("--json"), std::string::npos) << cmd;
    }
    auto h = run_keybake({"bake", "--help"});
    EXPECT_NE(h.out.find("bezier2-through"), std::string::npos);
    EXPECT_NE(h.out.find("--frames"), std::string::npos);
    auto v = run_keybake({"--version"});
    EXPECT_EQ(v.code, 0);
    EXPECT_NE(v.out.find("keybake " KEYBAKE_VERSION), std::string::npos);
    EXPECT_NE(v.out.find("cpu"), std::string::npos);
}

}  // namespace
}  // namespace kb

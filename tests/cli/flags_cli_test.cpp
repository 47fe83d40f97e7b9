// Flags that say what they do, through the keybake binary: values out of range and flags
// that contradict each other are exit 2 with one line and nothing written; --dry-run lists
// what a run would read and write; one pose is enough to render and to inspect.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/output_formats.h"
#include "render/video_settings.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

using test::tetra_dir;

size_t lines(const std::string& text) {
    return size_t(std::count(text.begin(), text.end(), '\n'));
}

TEST(FlagsCli, OutOfRangeAndContradictoryValuesAreOneLineExit2) {
    std::string d = tetra_dir("flags_range");
    const std::string out = d + "/out";
    const std::vector<std::vector<std::string>> cases = {
        {"--duration", "-2"}, {"--duration", "0"},    {"--duration", "1", "--times", "0,0.5,1"},
        {"--threads", "-1"},  {"--threads", "10000"}, {"--threads", "0"},
        {"--fps", "0"},       {"--device", "gpu"},    {"--sparse", "yes"},
    };
    for (const auto& extra : cases)
        for (const std::string& o : test::every_bake_output(out)) {
            std::vector<std::string> args = {"bake", d, "-o", o};
            args.insert(args.end(), extra.begin(), extra.end());
            auto r = run_keybake(args);
            EXPECT_EQ(r.code, 2) << extra[0] << " " << o << ": " << r.err;
            EXPECT_EQ(lines(r.err), 1u) << r.err;
            EXPECT_EQ(r.err.rfind("Error: " + extra[0], 0), 0u) << r.err;
            EXPECT_FALSE(fs::exists(out)) << extra[0] << " wrote " << out;
        }
}

// A flag of one output type given for another would do nothing: exit 2 naming it, one line,
// nothing written; with its own type it is taken.
TEST(FlagsCli, FlagsOfAnotherOutputTypeAreExit2) {
    std::string d = tetra_dir("flags_type");
    const std::string out = d + "/out";
    const std::vector<std::vector<std::string>> gltf_only = {{"--compress"},
                                                             {"--up", "z"},
                                                             {"--up", "y"},
                                                             {"--sparse", "off"},
                                                             {"--gltf-curve", "exact"}};
    for (const std::string& o : test::every_bake_output(out)) {
        const std::string ext = fs::path(o).extension().string();
        const bool gltf = ext == ".glb" || ext == ".gltf", ply = ext == ".ply";
        std::vector<std::vector<std::string>> cases = gltf_only;
        cases.push_back({"--ascii"});
        for (const auto& extra : cases) {
            const bool fits = extra[0] == "--ascii" ? ply : gltf;
            std::vector<std::string> args = {"bake", d, "-o", o, "-q"};
            args.insert(args.end(), extra.begin(), extra.end());
            auto r = run_keybake(args);
            if (fits) {
                EXPECT_EQ(r.code, 0) << extra[0] << " " << o << ": " << r.err;
                continue;
            }
            EXPECT_EQ(r.code, 2) << extra[0] << " " << o << ": " << r.err;
            EXPECT_EQ(lines(r.err), 1u) << r.err;
            EXPECT_EQ(r.err.rfind("Error: " + extra[0] + " is for ", 0), 0u) << r.err;
            EXPECT_NE(r.err.find("not " + o), std::string::npos) << r.err;
        }
        fs::remove_all(out);
    }
}

TEST(FlagsCli, MistypedFlagGetsDidYouMean) {
    std::string d = tetra_dir("flags_typo");
    auto r = run_keybake({"bake", d, "-o", d + "/a.glb", "--shceme", "linear"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--shceme (did you mean \"--scheme\"?)"), std::string::npos) << r.err;
    r = run_keybake({"bkae", d});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("(did you mean \"bake\"?)"), std::string::npos) << r.err;
    // Before the command: keybake's own flags, a misspelt one named, or the command's given
    // too early (not "A subcommand is required").
    r = run_keybake({"--versoin"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("Error: unknown option \"--versoin\" (did you mean \"--version\"?); "
                          "the command comes first",
                          0),
              0u)
        << r.err;
    r = run_keybake({"-q", "bake", d, "-o", d + "/a.glb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("Error: unknown option \"-q\"; the command comes first", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(d + "/a.glb"));
    EXPECT_EQ(run_keybake({"--version"}).code, 0);
    EXPECT_EQ(run_keybake({"--help"}).code, 0);
}

// bench --dir names the disk measured: a folder that is not there is exit 2, not made.
TEST(FlagsCli, BenchDirMustExist) {
    const std::string missing = test::scratch_dir("bench_dir") + "/no_such_folder";
    auto r = run_keybake({"bench", "--dir", missing, "--only", "files", "--quick"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("Error: --dir " + missing + ": no such directory", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(missing));
}

TEST(FlagsCli, VersionListsEveryOutputOfTheTable) {
    auto r = run_keybake({"--version"});
    ASSERT_EQ(r.code, 0);
    for (const OutputFormat& f : output_formats()) {
#ifndef KEYBAKE_HAS_RENDER
        if (f.command == OutputCommand::render) continue;
#endif
#ifndef KEYBAKE_HAS_VIDEO
        if (is_video_format(f.name)) continue;
#endif
        EXPECT_NE(r.out.find(std::string(" ") + f.name), std::string::npos) << f.name << r.out;
    }
#ifdef KEYBAKE_HAS_VIDEO
    EXPECT_NE(r.out.find("\nvideo: yes"), std::string::npos) << r.out;
#else
    EXPECT_NE(r.out.find("\nvideo: no"), std::string::npos) << r.out;
#endif
}

TEST(FlagsCli, DryRunListsKeyframesFramesAndOutputsWritingNothing) {
    std::string d = tetra_dir("flags_dry");
    const std::string out = d + "/out";
    auto r = run_keybake({"bake", d, "-o", out + "/f_%03d.ply", "--dry-run", "--json", "--frames",
                          "2:5", "--times", "0,0.5,2"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["dry_run"], true);
    ASSERT_EQ(j["keyframes"].size(), 3u);
    EXPECT_EQ(j["keyframes"][2]["time"], 2.0);
    EXPECT_EQ(j["keyframes"][1]["path"], d + "/t1.ply");
    EXPECT_EQ(j["frames"], 3);
    EXPECT_EQ(j["total_frames"], 61);
    EXPECT_EQ(j["outputs"],
              (nlohmann::json{out + "/f_002.ply", out + "/f_003.ply", out + "/f_004.ply"}));
    EXPECT_FALSE(fs::exists(out));

    r = run_keybake({"bake", d, "-o", out + "/anim.gltf", "--dry-run", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["outputs"],
              (nlohmann::json{out + "/anim.gltf", out + "/anim.bin"}));
    r = run_keybake({"bake", d, "-o", out + "/anim.pc2", "--dry-run"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("outputs (2): " + out + "/anim.pc2 " + out + "/anim.ply"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("nothing was written"), std::string::npos);
    EXPECT_FALSE(fs::exists(out));
}

TEST(FlagsCli, OnePoseIsEnoughToInspectAndRenderNotToBake) {
    std::string d = tetra_dir("flags_one", 1);
    auto r = run_keybake({"info", d});
    EXPECT_EQ(r.code, 0) << r.err;
    r = run_keybake({"bake", d, "-o", d + "/out/a.glb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err,
              "Error: at least 2 keyframes are needed to bake, got 1 (keybake render draws a "
              "single pose)\n");
#ifdef KEYBAKE_HAS_RENDER
    r = run_keybake(
        {"render", d, "-o", d + "/out/still.png", "--width", "64", "--height", "48", "-q"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(d + "/out/still.png"));
    r = run_keybake({"render", d, "-o", d + "/out/turn_%02d.png", "--turntable", "4", "--width",
                     "64", "--height", "48", "-q"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(d + "/out/turn_03.png"));
#endif
}

TEST(FlagsCli, StaleFramesAreReportedCleanedAndExistingOnesKept) {
    std::string d = tetra_dir("flags_stale");
    const std::string pattern = d + "/out/f_%03d.ply";
    ASSERT_EQ(run_keybake({"bake", d, "-o", pattern, "--fps", "60", "-q"}).code, 0);  // 0..24
    auto r = run_keybake({"bake", d, "-o", pattern, "--json"});  // 30 fps: frames 0..12
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("Warning: 12 frame file(s) of " + pattern +
                         " from an earlier run lie past this animation's last frame 12 (" + d +
                         "/out/f_013.ply ... " + d + "/out/f_024.ply): --clean removes them"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["stale_frames"], 12);
    EXPECT_TRUE(fs::exists(d + "/out/f_024.ply"));
    fs::path unrelated = d + "/out/f_024.ply.txt";
    test::write_file(unrelated, "not a frame");
    r = run_keybake({"bake", d, "-o", pattern, "--clean", "--json", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["cleaned"], 12);
    EXPECT_FALSE(fs::exists(d + "/out/f_013.ply"));
    EXPECT_TRUE(fs::exists(d + "/out/f_012.ply"));
    EXPECT_TRUE(fs::exists(unrelated));  // only files of the pattern go

    // --skip-existing writes only what is missing, and says so.
    const std::string kept = test::read_file(d + "/out/f_004.ply");
    fs::remove(d + "/out/f_005.ply");
    fs::remove(d + "/out/f_009.ply");
    test::write_file(d + "/out/f_004.ply", "kept as it is");
    r = run_keybake({"bake", d, "-o", pattern, "--skip-existing", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["kept_existing"], 11);
    EXPECT_EQ(j["outputs"], (nlohmann::json{d + "/out/f_005.ply", d + "/out/f_009.ply"}));
    EXPECT_NE(r.err.find("(11 already there, kept)"), std::string::npos) << r.err;
    EXPECT_EQ(test::read_file(d + "/out/f_004.ply"), "kept as it is");
    EXPECT_EQ(test::read_file(d + "/out/f_005.ply").size(), kept.size());

    // -n refuses an existing output, -y (the default) replaces it.
    r = run_keybake({"bake", d, "-o", pattern, "-n"});
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err.rfind("Error: " + d + "/out/f_000.ply: exists, and -n/--no-overwrite", 0), 0u)
        << r.err;
    EXPECT_EQ(run_keybake({"bake", d, "-o", pattern, "-y", "-q"}).code, 0);
    EXPECT_EQ(test::read_file(d + "/out/f_004.ply"), kept);
    for (const std::vector<std::string>& bad :
         {std::vector<std::string>{"-y", "-n"}, {"-y", "--skip-existing"}}) {
        std::vector<std::string> args = {"bake", d, "-o", pattern};
        args.insert(args.end(), bad.begin(), bad.end());
        EXPECT_EQ(run_keybake(args).code, 2) << bad[1];
    }
    r = run_keybake({"bake", d, "-o", d + "/out/a.glb", "--skip-existing"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--skip-existing is for one file per frame"), std::string::npos);
}

TEST(FlagsCli, OneFrameGoesToOneMeshFile) {
    std::string d = tetra_dir("flags_still");
    ASSERT_EQ(run_keybake({"bake", d, "-o", d + "/seq/f_%02d.ply", "--fps", "10", "-q"}).code, 0);
    for (const char* ext : {".ply", ".obj", ".off"}) {
        const std::string still = d + "/still" + ext;
        ASSERT_EQ(run_keybake({"bake", d, "-o", d + "/seq/f_%02d" + ext, "--fps", "10", "-q"}).code,
                  0);
        // --frames F: the same bytes as frame F of the sequence; --time T: the pose at T.
        ASSERT_EQ(
            run_keybake({"bake", d, "-o", still, "--fps", "10", "--frames", "2:3", "-q"}).code, 0);
        EXPECT_EQ(test::read_file(still), test::read_file(d + "/seq/f_02" + ext)) << ext;
        fs::remove(still);
        ASSERT_EQ(run_keybake({"bake", d, "-o", still, "--fps", "10", "--time", "0.3", "-q"}).code,
                  0);
        EXPECT_EQ(test::read_file(still), test::read_file(d + "/seq/f_03" + ext)) << ext;
        fs::remove(still);
    }
    // Several frames to one file: exit 2, one line, nothing written.
    auto r = run_keybake({"bake", d, "-o", d + "/still.ply", "--fps", "10"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "Error: " + d +
                         "/still.ply: 5 frames need a frame number field, e.g. frame_%04d.ply (or "
                         "--frames F, or --time T, for one frame)\n");
    r = run_keybake({"bake", d, "-o", d + "/still.ply", "--time", "0.5"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "Error: --time 0.5: outside the keyframe times 0 to 0.4 s\n");
    EXPECT_FALSE(fs::exists(d + "/still.ply"));
    r = run_keybake({"bake", d, "-o", d + "/a.glb", "--time", "0.1"});
    EXPECT_EQ(r.code, 2);
    EXPECT_FALSE(fs::exists(d + "/a.glb"));
    // The dry run says so.
    r = run_keybake({"bake", d, "-o", d + "/still.ply", "--time", "0.1", "--dry-run", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["time"], 0.1);
    EXPECT_EQ(j["outputs"], nlohmann::json::array({d + "/still.ply"}));
}

// Starts `keybake args...` and returns its pid (the caller waits for it).
pid_t start_keybake(std::vector<std::string> args) {
    args.insert(args.begin(), KEYBAKE_EXE);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = fork();
    if (pid == 0) {
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

TEST(FlagsCli, SlicesOfOnePatternRunSideBySideOverlappingOnesDoNot) {
    std::string d = tetra_dir("flags_slices");
    const std::string pattern = d + "/out/f_%06d.ply";
    // 0.4 s at 50000 fps: 20001 frames; the first slice runs long enough to be caught.
    pid_t first =
        start_keybake({"bake", d, "-o", pattern, "--fps", "50000", "--frames", "0:15000", "-q"});
    ASSERT_GT(first, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto overlap = run_keybake({"bake", d, "-o", pattern, "--fps", "50000", "--frames", "14000:"});
    auto disjoint =
        run_keybake({"bake", d, "-o", pattern, "--fps", "50000", "--frames", "15000:", "-q"});
    int status = 0;
    bool first_still_running = waitpid(first, &status, WNOHANG) == 0;
    if (first_still_running) waitpid(first, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_EQ(disjoint.code, 0) << disjoint.err;  // a disjoint slice never waits or fails
    if (!first_still_running) GTEST_SKIP() << "the first slice ended before the others started";
    EXPECT_EQ(overlap.code, 1);
    EXPECT_EQ(overlap.err, "Error: " + pattern + ": another keybake (pid " + std::to_string(first) +
                               ") is writing frames 0:15000 of this output now; wait for it to "
                               "finish, or write elsewhere\n");
    // The two slices wrote what one run writes.
    EXPECT_EQ(test::read_file(d + "/out/f_014999.ply").size(),
              test::read_file(d + "/out/f_015000.ply").size());
    size_t files = 0;
    for (auto& e : fs::directory_iterator(d + "/out")) files += e.is_regular_file();
    EXPECT_EQ(files, 20001u);
}

TEST(FlagsCli, SecondRunOnTheSameOutputFailsAtOnceNamingTheFirst) {
    std::string d = tetra_dir("flags_lock");
    const std::string pattern = d + "/out/f_%06d.ply";
    // The first run: many small frames, long enough to be caught mid-run.
    pid_t first = start_keybake({"bake", d, "-o", pattern, "--fps", "50000", "-q"});
    ASSERT_GT(first, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto r = run_keybake({"bake", d, "-o", pattern, "--fps", "30"});
    int status = 0;
    bool first_still_running = waitpid(first, &status, WNOHANG) == 0;
    if (first_still_running) {
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_EQ(r.err, "Error: " + pattern + ": another keybake (pid " + std::to_string(first) +
                             ") is writing this output now; wait for it to finish, or write "
                             "elsewhere\n");
        waitpid(first, &status, 0);
    }
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    if (!first_still_running) GTEST_SKIP() << "the first run ended before the second started";
    // Once the first is done, the output is free again.
    EXPECT_EQ(run_keybake({"bake", d, "-o", pattern, "--fps", "30", "-q", "--clean"}).code, 0);
}

}  // namespace
}  // namespace kb

#include "io/inputs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "io/frame_pattern.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

TEST(NaturalSort, NumbersCompareByValue) {
    std::vector<std::string> v = {"pose_10.ply", "pose_2.ply",   "pose_1.ply", "pose_02b.ply",
                                  "a.ply",       "pose_100.ply", "pose_9.ply"};
    std::sort(v.begin(), v.end(), natural_less);
    std::vector<std::string> want = {"a.ply",      "pose_1.ply",  "pose_2.ply",  "pose_02b.ply",
                                     "pose_9.ply", "pose_10.ply", "pose_100.ply"};
    EXPECT_EQ(v, want);
    EXPECT_FALSE(natural_less("x", "x"));
    EXPECT_TRUE(natural_less("frame_0002", "frame_10"));
    EXPECT_NE(natural_less("p_02", "p_2"), natural_less("p_2", "p_02")) << "strict weak order";
}

TEST(ExpandInputs, DirectoryListsPoseFilesInNaturalOrder) {
    std::string dir = test::scratch_dir("expand_dir");
    for (const char* n : {"pose_10.ply", "pose_2.PLY", "pose_1.ply", "notes.txt", "pose_3.Ply"})
        test::write_file(dir + "/" + n, "x");
    auto paths = expand_inputs({dir});
    std::vector<std::string> want = {dir + "/pose_1.ply", dir + "/pose_2.PLY", dir + "/pose_3.Ply",
                                     dir + "/pose_10.ply"};
    EXPECT_EQ(paths, want);
}

TEST(ExpandInputs, ListFileResolvesRelativeToItsDirectory) {
    std::string dir = test::scratch_dir("expand_list");
    test::write_file(dir + "/b.ply", "x");
    test::write_file(dir + "/a.ply", "x");
    test::write_file(dir + "/poses.txt", "# keyframes\nb.ply\n\n  a.ply  \r\n");
    auto paths = expand_inputs({"@" + dir + "/poses.txt", dir + "/a.ply"});
    std::vector<std::string> want = {dir + "/b.ply", dir + "/a.ply", dir + "/a.ply"};
    EXPECT_EQ(paths, want);
}

TEST(ExpandInputs, ProblemsAreInputErrorsNamingThePath) {
    std::string dir = test::scratch_dir("expand_errors");
    auto message = [](const std::vector<std::string>& args) {
        try {
            expand_inputs(args);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message({dir + "/missing.ply"}), dir + "/missing.ply: no such file or directory");
    EXPECT_NE(message({dir}).find("directory has no pose files"), std::string::npos);
    test::write_file(dir + "/list.txt", "x.ply\nmissing.ply\n");
    test::write_file(dir + "/x.ply", "x");
    EXPECT_NE(message({"@" + dir + "/list.txt"}).find("list.txt: line 2: no such file"),
              std::string::npos);
    EXPECT_NE(message({"@" + dir + "/nolist.txt"}).find("cannot open list file"),
              std::string::npos);
}

// The message of the InputError expand_inputs throws, or "no error".
std::string expand_error(const std::vector<std::string>& args, const InputOptions& options = {}) {
    try {
        expand_inputs(args, options);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

// "pose_07.ply"
std::string pose_name(int i, const std::string& ext) {
    std::string number = std::to_string(i);
    if (number.size() < 2) number.insert(0, 1, '0');
    return "pose_" + number + ext;
}

InputOptions ext_option(const std::string& ext) {
    InputOptions o;
    o.ext = ext;
    return o;
}

InputOptions exclude_option(std::vector<std::string> exclude) {
    InputOptions o;
    o.exclude = std::move(exclude);
    return o;
}

// pose_00 … pose_(n-1) with extension `ext` in `dir`.
void write_poses(const std::string& dir, int n, const std::string& ext) {
    for (int i = 0; i < n; ++i) test::write_file(dir + "/" + pose_name(i, ext), "x");
}

TEST(ExpandInputs, DirectoryWithSeveralPoseTypesIsAnErrorCountingThem) {
    std::string dir = test::scratch_dir("expand_twins");
    write_poses(dir, 12, ".ply");
    write_poses(dir, 11, ".off");  // pose_00.off … twins of the .ply files
    EXPECT_EQ(expand_error({dir}),
              dir +
                  ": holds pose files of several types (12 .ply, 11 .off): keep one type per "
                  "directory or pick one with --ext ply");
    // Case does not make a type: .OFF counts as .off; the suggestion is the most numerous.
    std::string dir2 = test::scratch_dir("expand_twins_case");
    write_poses(dir2, 2, ".ply");
    write_poses(dir2, 3, ".OFF");
    test::write_file(dir2 + "/extra.off", "x");
    EXPECT_EQ(expand_error({dir2}),
              dir2 +
                  ": holds pose files of several types (4 .off, 2 .ply): keep one type per "
                  "directory or pick one with --ext off");
}

TEST(ExpandInputs, ExtPicksOneTypeFromDirectoriesInNaturalOrder) {
    std::string dir = test::scratch_dir("expand_ext");
    write_poses(dir, 12, ".ply");
    write_poses(dir, 11, ".off");
    test::write_file(dir + "/pose_2.obj", "x");
    std::vector<std::string> want;
    for (int i = 0; i < 12; ++i) want.push_back(dir + "/" + pose_name(i, ".ply"));
    for (const char* ext : {"ply", ".ply", "PLY", ".Ply"})
        EXPECT_EQ(expand_inputs({dir}, ext_option(ext)), want) << ext;

    // Files named on the command line are taken as they are, whatever --ext says.
    auto paths = expand_inputs({dir + "/pose_03.off", dir}, ext_option("ply"));
    ASSERT_EQ(paths.size(), 13u);
    EXPECT_EQ(paths[0], dir + "/pose_03.off");
    EXPECT_EQ(paths[1], dir + "/pose_00.ply");

    // No file of the chosen type: the directory error, saying what was skipped.
    std::string msg = expand_error({dir}, ext_option("stl"));
    EXPECT_NE(msg.find(dir + ": directory has no pose files"), std::string::npos) << msg;
    EXPECT_NE(msg.find("skipped 24 files not .stl (--ext stl)"), std::string::npos) << msg;
}

TEST(ExpandInputs, ExtThatIsNotAPoseTypeIsAnErrorNamingTheTypes) {
    std::string dir = test::scratch_dir("expand_bad_ext");
    write_poses(dir, 2, ".ply");
    for (const char* ext : {"txt", ".png", ".", "plyy"})
        EXPECT_EQ(expand_error({dir}, ext_option(ext)),
                  std::string("--ext ") + ext + ": not a pose type (use ply, off, obj, stl or om)");
    // Checked even when no directory is given.
    EXPECT_NE(expand_error({dir + "/pose_00.ply"}, ext_option("gif")).find("not a pose type"),
              std::string::npos);
    // Every pose type is accepted, in any case (here: none of them in the directory).
    for (const char* ext : {"OM", ".stl", "Obj"})
        EXPECT_NE(expand_error({dir}, ext_option(ext)).find("directory has no pose files"),
                  std::string::npos)
            << ext;
}

TEST(ExpandInputs, HiddenFilesInADirectoryAreSkipped) {
    std::string dir = test::scratch_dir("expand_hidden");
    write_poses(dir, 2, ".ply");
    // An editor's copy, a writer's temporary, a hidden pose of another type: none counts.
    for (const char* n :
         {".pose_00.ply", ".frame_0001.ply.tmp.ply", ".pose_00.off", "._pose_01.ply"})
        test::write_file(dir + "/" + n, "x");
    std::vector<std::string> want = {dir + "/pose_00.ply", dir + "/pose_01.ply"};
    EXPECT_EQ(expand_inputs({dir}), want);
    // Named on the command line, a hidden file is read like any other.
    EXPECT_EQ(expand_inputs({dir + "/.pose_00.off"}),
              std::vector<std::string>{dir + "/.pose_00.off"});

    std::string only_hidden = test::scratch_dir("expand_only_hidden");
    test::write_file(only_hidden + "/.a.ply", "x");
    std::string msg = expand_error({only_hidden});
    EXPECT_NE(msg.find("directory has no pose files"), std::string::npos) << msg;
    EXPECT_NE(msg.find("skipped 1 hidden file"), std::string::npos) << msg;
}

TEST(ExpandInputs, OutputFramesOfThisRunInTheInputDirectoryAreNotInputs) {
    std::string dir = test::scratch_dir("expand_exclude_frames");
    write_poses(dir, 2, ".ply");
    for (const char* n : {"frame_0000.ply", "frame_0001.ply", "frame_0002.ply", "frame_12345.ply"})
        test::write_file(dir + "/" + n, "x");
    test::write_file(dir + "/frame_12.ply", "x");  // a pose: %04d never writes this name
    std::vector<std::string> want = {dir + "/frame_12.ply", dir + "/pose_00.ply",
                                     dir + "/pose_01.ply"};
    EXPECT_EQ(expand_inputs({dir}, exclude_option({dir + "/frame_%04d.ply"})), want);
    // The same with Blender's hashes, another spelling of the directory, or other outputs
    // beside it.
    EXPECT_EQ(expand_inputs({dir}, exclude_option({dir + "/./x/../frame_####.ply"})), want);
    EXPECT_EQ(expand_inputs({dir}, exclude_option({dir + "/anim.glb", dir + "/frame_%04d.ply"})),
              want);
    // A pattern elsewhere excludes nothing here.
    EXPECT_EQ(expand_inputs({dir}, exclude_option({dir + "/out/frame_%04d.ply"})).size(), 7u);

    // Without the exclusion the outputs would be keyframes (the issue's second run).
    EXPECT_EQ(expand_inputs({dir}).size(), 7u);

    // A directory holding only this run's outputs keeps the no-pose-files error.
    std::string frames = test::scratch_dir("expand_exclude_only_frames");
    test::write_file(frames + "/f_001.ply", "x");
    test::write_file(frames + "/f_002.ply", "x");
    std::string msg = expand_error({frames}, exclude_option({frames + "/f_%03d.ply"}));
    EXPECT_NE(msg.find(frames + ": directory has no pose files"), std::string::npos) << msg;
    EXPECT_NE(msg.find("skipped 2 outputs of this run"), std::string::npos) << msg;
}

TEST(ExpandInputs, RestMeshOfAPc2OutputIsNotAnInput) {
    std::string dir = test::scratch_dir("expand_exclude_rest");
    write_poses(dir, 3, ".ply");
    test::write_file(dir + "/anim.ply", "x");  // keybake wrote it beside anim.pc2 last time
    InputOptions options = exclude_option({dir + "/anim.pc2", dir + "/anim.ply"});
    std::vector<std::string> want = {dir + "/pose_00.ply", dir + "/pose_01.ply",
                                     dir + "/pose_02.ply"};
    EXPECT_EQ(expand_inputs({dir}, options), want);
    // Also when a shell glob (poses/*.ply) or a list names it.
    std::vector<std::string> glob = {dir + "/anim.ply", dir + "/pose_00.ply", dir + "/pose_01.ply",
                                     dir + "/pose_02.ply"};
    EXPECT_EQ(expand_inputs(glob, options), want);
    test::write_file(dir + "/list.txt", "anim.ply\npose_00.ply\npose_01.ply\npose_02.ply\n");
    EXPECT_EQ(expand_inputs({"@" + dir + "/list.txt"}, options), want);
    // Nothing else given: an error rather than no keyframes.
    EXPECT_EQ(expand_error({dir + "/anim.ply"}, options),
              dir + "/anim.ply: is an output of this run, so not an input (no other inputs left)");
}

TEST(ExpandInputs, IsOutputOfComparesFilesNotSpellings) {
    std::string dir = test::scratch_dir("is_output_of");
    test::write_file(dir + "/a.ply", "x");
    EXPECT_TRUE(is_output_of(dir + "/a.ply", dir + "/a.ply"));
    EXPECT_TRUE(is_output_of(dir + "/./a.ply", dir + "/missing/../a.ply"));
    EXPECT_FALSE(is_output_of(dir + "/a.ply", dir + "/b.ply"));
    std::filesystem::create_symlink(dir + "/a.ply", dir + "/link.ply");
    EXPECT_TRUE(is_output_of(dir + "/link.ply", dir + "/a.ply"));

    const std::string pattern = dir + "/f/frame_%04d.ply";
    EXPECT_TRUE(is_output_of(dir + "/f/frame_0007.ply", pattern));  // need not exist
    EXPECT_TRUE(is_output_of(dir + "/f/frame_12345.ply", pattern));
    EXPECT_FALSE(is_output_of(dir + "/f/frame_7.ply", pattern));
    EXPECT_FALSE(is_output_of(dir + "/f/frame_00007.ply", pattern));
    EXPECT_FALSE(is_output_of(dir + "/f/frame_-001.ply", pattern));
    EXPECT_FALSE(is_output_of(dir + "/f/frame_.ply", pattern));
    EXPECT_FALSE(is_output_of(dir + "/f/frame_0007.off", pattern));
    EXPECT_FALSE(is_output_of(dir + "/g/frame_0007.ply", pattern));
    EXPECT_FALSE(is_output_of(dir + "/f/sub/frame_0007.ply", pattern));
    EXPECT_TRUE(is_output_of(dir + "/f/frame_0007.ply", dir + "/f/frame_####.ply"));
    EXPECT_TRUE(is_output_of(dir + "/f/frame_7.ply", dir + "/f/frame_%d.ply"));
    EXPECT_TRUE(is_output_of(dir + "/f/frame_  7.ply", dir + "/f/frame_%3d.ply"));
    EXPECT_FALSE(is_output_of(dir + "/f/frame_007.ply", dir + "/f/frame_%3d.ply"));

    // Relative spellings against absolute ones (the working directory decides).
    auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(dir);
    EXPECT_TRUE(is_output_of("f/frame_0001.ply", pattern));
    EXPECT_TRUE(is_output_of(dir + "/frame_0001.ply", "frame_%04d.ply"));
    EXPECT_TRUE(is_output_of("a.ply", dir + "/a.ply"));
    std::filesystem::current_path(cwd);

    // An output that is not a valid pattern is a plain name, and never throws.
    EXPECT_TRUE(is_output_of(dir + "/100%.ply", dir + "/100%.ply"));
    EXPECT_FALSE(is_output_of(dir + "/100.ply", dir + "/100%.ply"));
    // A one-file output with a field-like name matches itself too.
    EXPECT_TRUE(is_output_of(dir + "/take#1.ply", dir + "/take#1.ply"));
}

}  // namespace
}  // namespace kb

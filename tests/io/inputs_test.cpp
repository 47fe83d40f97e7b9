#include "io/inputs.h"

#include <gtest/gtest.h>

#include <algorithm>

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
    for (const char* n : {"pose_10.ply", "pose_2.PLY", "pose_1.off", "notes.txt", "pose_3.obj"})
        test::write_file(dir + "/" + n, "x");
    auto paths = expand_inputs({dir});
    std::vector<std::string> want = {dir + "/pose_1.off", dir + "/pose_2.PLY", dir + "/pose_3.obj",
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

TEST(FramePattern, FormatsWidthAndPadding) {
    auto p = parse_frame_pattern("out/frame_%04d.ply");
    ASSERT_TRUE(p);
    EXPECT_EQ(p->format(7), "out/frame_0007.ply");
    EXPECT_EQ(p->format(12345), "out/frame_12345.ply");
    EXPECT_EQ(parse_frame_pattern("f%d.off")->format(42), "f42.off");
    EXPECT_EQ(parse_frame_pattern("100%%/f_%3d.obj")->format(5), "100%/f_  5.obj");
    EXPECT_FALSE(parse_frame_pattern("anim.ply"));
    EXPECT_THROW(parse_frame_pattern("f_%04d_%d.ply"), InputError);
    EXPECT_THROW(parse_frame_pattern("f_%s.ply"), InputError);
    EXPECT_THROW(parse_frame_pattern("f_%04.ply"), InputError);
}

}  // namespace
}  // namespace kb

#include "io/frame_pattern.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace kb {
namespace {

// The message of the InputError `f` throws, or "no error".
template <class F>
std::string error_of(F f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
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

TEST(FramePattern, HashesAreAZeroPaddedFieldAsInBlender) {
    auto p = parse_frame_pattern("f_####.ply");
    ASSERT_TRUE(p);
    EXPECT_EQ(p->format(7), "f_0007.ply");
    EXPECT_EQ(p->format(12345), "f_12345.ply");
    EXPECT_EQ(p->width, 4);
    EXPECT_TRUE(p->zero_pad);
    EXPECT_TRUE(p->hashes);
    // The same names as %04d, for every frame.
    auto q = parse_frame_pattern("f_%04d.ply");
    for (int64_t f : {0, 9, 10, 999, 1000, 9999, 10000, 123456789})
        EXPECT_EQ(p->format(f), q->format(f)) << f;
    EXPECT_FALSE(q->hashes);

    auto one = parse_frame_pattern("#");
    ASSERT_TRUE(one);
    EXPECT_EQ(one->width, 1);
    EXPECT_EQ(one->format(7), "7");
    EXPECT_EQ(one->format(12), "12");
    EXPECT_EQ(parse_frame_pattern("frames/frame_#.obj")->format(3), "frames/frame_3.obj");
    EXPECT_EQ(parse_frame_pattern("##_take.off")->format(5), "05_take.off");
    EXPECT_EQ(parse_frame_pattern("100%%_###.ply")->format(5), "100%_005.ply");
    EXPECT_EQ(parse_frame_pattern(std::string(18, '#'))->width, 18);
}

TEST(FramePattern, HashesInADirectoryNameAreLiteral) {
    auto p = parse_frame_pattern("take#2/f_%04d.ply");
    ASSERT_TRUE(p);
    EXPECT_EQ(p->format(1), "take#2/f_0001.ply");
    EXPECT_EQ(parse_frame_pattern("take#2/f_##.ply")->format(1), "take#2/f_01.ply");
    EXPECT_FALSE(parse_frame_pattern("take#2/anim.ply"));
}

TEST(FramePattern, TwoFieldsOrTooManyHashesAreErrors) {
    for (const char* bad : {"a#b#.ply", "f_%d#.ply", "f_##%04d.ply", "f_%04d_#.ply", "#_#"})
        EXPECT_EQ(error_of([&] { parse_frame_pattern(bad); }),
                  std::string(bad) + ": more than one frame field");
    std::string wide = "f_" + std::string(19, '#') + ".ply";
    EXPECT_EQ(error_of([&] { parse_frame_pattern(wide); }),
              wide + ": frame field at character 3 has 19 '#', more than 18 digits");
    // %% stays a literal % beside hashes; a bad % field is still reported as one.
    EXPECT_TRUE(parse_frame_pattern("%%#"));
    EXPECT_NE(error_of([&] { parse_frame_pattern("f_#%s.ply"); }).find("bad frame field"),
              std::string::npos);
}

TEST(FramePattern, NarrowFieldIsAnErrorForTheLastFrame) {
    const std::string text = "out/f_%03d.ply";
    auto p = *parse_frame_pattern(text);
    EXPECT_NO_THROW(check_frame_field_fits(p, 0, text));
    EXPECT_NO_THROW(check_frame_field_fits(p, 999, text));
    EXPECT_EQ(error_of([&] { check_frame_field_fits(p, 1000, text); }),
              "out/f_%03d.ply: the frame field has 3 digits, too narrow for frame 1000 (use %04d "
              "or wider)");
    EXPECT_EQ(error_of([&] { check_frame_field_fits(p, 1200, text); }),
              "out/f_%03d.ply: the frame field has 3 digits, too narrow for frame 1200 (use %04d "
              "or wider)");
    EXPECT_EQ(error_of([&] { check_frame_field_fits(p, 123456, text); }),
              "out/f_%03d.ply: the frame field has 3 digits, too narrow for frame 123456 (use "
              "%06d or wider)");

    // %d has no width: it never is too narrow.
    auto plain = *parse_frame_pattern("f_%d.ply");
    EXPECT_NO_THROW(check_frame_field_fits(plain, 999999999999, "f_%d.ply"));

    // Space padded (%4d) is a fixed width too: wider numbers would break the names' width.
    auto spaced = *parse_frame_pattern("f_%4d.ply");
    EXPECT_NO_THROW(check_frame_field_fits(spaced, 9999, "f_%4d.ply"));
    EXPECT_EQ(error_of([&] { check_frame_field_fits(spaced, 10000, "f_%4d.ply"); }),
              "f_%4d.ply: the frame field has 4 digits, too narrow for frame 10000 (use %5d or "
              "wider)");

    // Hashes: the suggestion is written in hashes.
    auto hashes = *parse_frame_pattern("f_###.ply");
    EXPECT_NO_THROW(check_frame_field_fits(hashes, 999, "f_###.ply"));
    EXPECT_EQ(error_of([&] { check_frame_field_fits(hashes, 1000, "f_###.ply"); }),
              "f_###.ply: the frame field has 3 digits, too narrow for frame 1000 (use #### or "
              "wider)");
    auto single = *parse_frame_pattern("#.ply");
    EXPECT_NO_THROW(check_frame_field_fits(single, 9, "#.ply"));
    EXPECT_THROW(check_frame_field_fits(single, 10, "#.ply"), InputError);
}

}  // namespace
}  // namespace kb

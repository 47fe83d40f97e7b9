#include "core/timeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace kb {
namespace {

// Runs `fn`, expects an InputError whose message contains `part`.
template <class Fn>
void expect_input_error(Fn fn, const std::string& part) {
    try {
        fn();
        ADD_FAILURE() << "no InputError; expected one containing: " << part;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << "message: " << e.what() << "\nexpected to contain: " << part;
    }
}

TEST(Timeline, UniformTimesUseTheDefaultDuration) {
    std::vector<double> t = uniform_key_times(11, 0);
    ASSERT_EQ(t.size(), 11u);
    EXPECT_EQ(t.front(), 0.0);
    EXPECT_EQ(t.back(), 2.0);  // 0.2 s * (p - 1)
    for (size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], 0.2 * double(k), 1e-15);
    EXPECT_EQ(uniform_key_times(3, -1).back(), 0.4);
    std::vector<double> d = uniform_key_times(4, 3);
    EXPECT_EQ(d, (std::vector<double>{0, 1, 2, 3}));
}

TEST(Timeline, FrameCountOfThePapersRun) {
    // 11 keyframes over 2 s.
    EXPECT_EQ(make_timeline(11, 0, {}, 30).frame_count(), 61);
    EXPECT_EQ(make_timeline(11, 0, {}, 68).frame_count(), 137);
    EXPECT_EQ(make_timeline(11, 2, {}, 68).frame_count(), 137);
}

TEST(Timeline, FrameCountFloorsWhenDurationTimesFpsIsNotWhole) {
    // 1.05 s * 30 fps = 31.5 -> frames 0..31, the last at 1.0333 s, before t_last.
    Timeline tl = make_timeline(4, 1.05, {}, 30);
    EXPECT_EQ(tl.frame_count(), 32);
    EXPECT_LT(tl.frame_time(31), tl.key_times.back());
    EXPECT_GT(tl.frame_time(32), tl.key_times.back());
    // 0.7 * 10 is 7.000000000000001 and (0.3 - 0.1) * 10 is 1.9999999999999998: the 1e-9
    // keeps whole products whole either way.
    EXPECT_EQ(make_timeline(2, 0.7, {}, 10).frame_count(), 8);
    EXPECT_EQ(make_timeline(2, 0, {0.1, 0.3}, 10).frame_count(), 3);
    Timeline times = make_timeline(3, 0, {0, 0.1, 0.3}, 10);
    EXPECT_EQ(times.frame_count(), 4);
    // A span shorter than one frame still has frame 0.
    EXPECT_EQ(make_timeline(2, 0.01, {}, 30).frame_count(), 1);
}

TEST(Timeline, FrameTimesStartAtTheFirstKeyframe) {
    Timeline tl = make_timeline(3, 0, {1.5, 2, 2.5}, 4);
    EXPECT_EQ(tl.frame_count(), 5);
    EXPECT_EQ(tl.frame_time(0), 1.5);
    EXPECT_EQ(tl.frame_time(1), 1.75);
    EXPECT_EQ(tl.frame_time(4), 2.5);  // D * F whole: the last keyframe is hit exactly
    EXPECT_EQ(tl.key_times, (std::vector<double>{1.5, 2, 2.5}));
    EXPECT_EQ(tl.fps, 4);
}

TEST(Timeline, ExplicitTimesIgnoreTheDuration) {
    Timeline tl = make_timeline(3, 10, {0, 0.25, 0.4}, 30);
    EXPECT_EQ(tl.key_times.back(), 0.4);
    EXPECT_EQ(tl.frame_count(), 13);
}

TEST(Timeline, OneKeyframeIsOneFrame) {
    Timeline one = make_timeline(1, 0, {}, 30);
    EXPECT_EQ(one.key_times, (std::vector<double>{0.0}));
    EXPECT_EQ(one.frame_count(), 1);
    EXPECT_EQ(make_timeline(1, 0, {2.5}, 24).frame_time(0), 2.5);
    expect_input_error([] { make_timeline(0, 0, {}, 30); }, "no keyframes");
}

TEST(Timeline, RejectsAWrongTimesCount) {
    expect_input_error(
        [] {
            make_timeline(5, 0, {0, 1, 2, 3}, 30);
        },
        "times has 4 values for 5 keyframes");
    expect_input_error(
        [] {
            make_timeline(2, 0, {0, 1, 2}, 30);
        },
        "times has 3 values for 2 keyframes");
}

TEST(Timeline, RejectsTimesThatDoNotIncrease) {
    expect_input_error(
        [] {
            make_timeline(4, 0, {0, 0.4, 0.2, 1}, 30);
        },
        "times: value 3 (0.2) is not greater than value 2 (0.4)");
    expect_input_error(
        [] {
            make_timeline(3, 0, {0, 1, 1}, 30);
        },
        "times: value 3 (1) is not greater than value 2 (1)");
}

TEST(Timeline, RejectsNonFiniteTimes) {
    expect_input_error(
        [] {
            make_timeline(3, 0, {0, NAN, 1}, 30);
        },
        "times: value 2 is not a finite number");
    expect_input_error(
        [] {
            make_timeline(3, 0, {0, 1, INFINITY}, 30);
        },
        "times: value 3 is not a finite number (inf)");
}

TEST(Timeline, RejectsBadFps) {
    for (double fps : {0.0, -30.0, double(NAN), double(INFINITY)})
        expect_input_error([&] { make_timeline(3, 0, {}, fps); },
                           "fps must be a finite number greater than 0");
    expect_input_error([] { make_timeline(3, 0, {}, -30); }, "got -30");
}

TEST(Timeline, RejectsFpsGivingTooManyFrames) {
    // 0.4 s at 1e9 fps = 4e8 frames.
    expect_input_error([] { make_timeline(3, 0, {}, 1e9); }, "more than 100000000 frames");
    expect_input_error(
        [] {
            make_timeline(2, 0, {0, 1e300}, 1e300);
        },
        "more than 100000000 frames");
    // Just under the limit is fine (nothing is allocated per frame).
    EXPECT_EQ(make_timeline(2, 1, {}, 99999999).frame_count(), 100000000);
}

TEST(Timeline, RejectsANonFiniteDuration) {
    expect_input_error([] { make_timeline(3, INFINITY, {}, 30); },
                       "duration must be a finite number");
    expect_input_error([] { make_timeline(3, NAN, {}, 30); }, "duration");
}

TEST(ParseTimes, CommasAndWhitespace) {
    EXPECT_EQ(parse_times("0,0.25,0.4", "--times"), (std::vector<double>{0, 0.25, 0.4}));
    EXPECT_EQ(parse_times("0, 0.25,  0.4 ", "--times"), (std::vector<double>{0, 0.25, 0.4}));
    EXPECT_EQ(parse_times("0 0.25\t0.4", "--times"), (std::vector<double>{0, 0.25, 0.4}));
    EXPECT_EQ(parse_times("1e-1,+2,-0.5,3.", "--times"), (std::vector<double>{0.1, 2, -0.5, 3}));
    EXPECT_EQ(parse_times("0,1,", "--times"), (std::vector<double>{0, 1}));
}

TEST(ParseTimes, FileWithCommentsAndBlankLines) {
    std::string text =
        "# keyframe times, seconds\n"
        "0\n"
        "\n"
        "0.25   # slow in\r\n"
        "  0.4\n"
        "1#end\n";
    EXPECT_EQ(parse_times(text, "times.txt"), (std::vector<double>{0, 0.25, 0.4, 1}));
}

TEST(ParseTimes, ErrorsNameTheSourceAndLine) {
    expect_input_error([] { parse_times("0\n0.5\nabc\n1\n", "times.txt"); },
                       "times.txt: line 3: not a number: \"abc\"");
    expect_input_error([] { parse_times("# c\n0\n1 inf\n", "t.txt"); },
                       "t.txt: line 3: not a finite number: \"inf\"");
    expect_input_error([] { parse_times("0\n\n0.5x\n", "t.txt"); },
                       "t.txt: line 3: not a number: \"0.5x\"");
}

TEST(ParseTimes, ErrorsNameTheSourceAndValue) {
    expect_input_error([] { parse_times("0,0.5,abc", "--times"); },
                       "--times: value 3: not a number: \"abc\"");
    expect_input_error([] { parse_times("0,nan", "--times"); },
                       "--times: value 2: not a finite number: \"nan\"");
    expect_input_error([] { parse_times("0,,1", "--times"); }, "--times: value 2: empty value");
    expect_input_error([] { parse_times(",0", "--times"); }, "--times: value 1: empty value");
    expect_input_error([] { parse_times("0,1e999", "--times"); },
                       "--times: value 2: out of range: \"1e999\"");
    expect_input_error([] { parse_times("0;1", "--times"); }, "not a number: \"0;1\"");
    expect_input_error([] { parse_times("0x10", "--times"); }, "not a number");
}

TEST(ParseTimes, NothingGiven) {
    expect_input_error([] { parse_times("", "--times"); }, "--times: no times given");
    expect_input_error([] { parse_times("# only a comment\n\n", "t.txt"); },
                       "t.txt: no times given");
}

TEST(FrameRange, EmptySpecIsEveryFrame) {
    FrameRange r = parse_frame_range("", 61);
    EXPECT_EQ(r.first, 0);
    EXPECT_EQ(r.last, 61);
    EXPECT_EQ(r.count(), 61);
}

TEST(FrameRange, EitherSideMayBeEmpty) {
    FrameRange r = parse_frame_range(":50", 61);
    EXPECT_EQ(r.first, 0);
    EXPECT_EQ(r.last, 50);
    r = parse_frame_range("50:", 61);
    EXPECT_EQ(r.first, 50);
    EXPECT_EQ(r.last, 61);
    r = parse_frame_range(":", 61);
    EXPECT_EQ(r.first, 0);
    EXPECT_EQ(r.last, 61);
}

TEST(FrameRange, BothSides) {
    FrameRange r = parse_frame_range("10:20", 61);
    EXPECT_EQ(r.first, 10);
    EXPECT_EQ(r.last, 20);
    EXPECT_EQ(r.count(), 10);
    r = parse_frame_range("0:1", 61);
    EXPECT_EQ(r.count(), 1);
}

TEST(FrameRange, EndIsClippedToTheFrameCount) {
    FrameRange r = parse_frame_range("40:1000", 61);
    EXPECT_EQ(r.first, 40);
    EXPECT_EQ(r.last, 61);
    r = parse_frame_range(":99999999999", 61);
    EXPECT_EQ(r.last, 61);
}

TEST(FrameRange, SingleFrameWithoutAColon) {
    FrameRange r = parse_frame_range("5", 61);
    EXPECT_EQ(r.first, 5);
    EXPECT_EQ(r.last, 6);
    expect_input_error([] { parse_frame_range("61", 61); }, "is not below the frame count 61");
}

TEST(FrameRange, Errors) {
    expect_input_error([] { parse_frame_range("50:10", 61); }, "frames 50:10: start is after end");
    expect_input_error([] { parse_frame_range("10:10", 61); }, "frames 10:10 selects no frames");
    expect_input_error([] { parse_frame_range("61:", 61); },
                       "frames 61:: start 61 is not below the frame count 61");
    expect_input_error([] { parse_frame_range("70:80", 61); }, "start 70 is not below");
    expect_input_error([] { parse_frame_range("-5:10", 61); },
                       "frames -5:10: \"-5\" is not a frame number");
    expect_input_error([] { parse_frame_range("1:-1", 61); }, "\"-1\" is not a frame number");
    expect_input_error([] { parse_frame_range("1.5:10", 61); }, "\"1.5\" is not a frame number");
    expect_input_error([] { parse_frame_range("10:20x", 61); }, "\"20x\" is not a frame number");
    expect_input_error([] { parse_frame_range(" 1:10", 61); }, "\" 1\" is not a frame number");
    expect_input_error([] { parse_frame_range("+1:10", 61); }, "is not a frame number");
    expect_input_error([] { parse_frame_range("1:2:3", 61); }, "frames 1:2:3: expected A:B");
    expect_input_error([] { parse_frame_range("abc", 61); }, "\"abc\" is not a frame number");
    expect_input_error([] { parse_frame_range("99999999999999999999:", 61); },
                       "is not a frame number");
}

}  // namespace
}  // namespace kb

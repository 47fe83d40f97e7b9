// Video outputs (#14) end to end, read back with FFmpeg's command-line tools (install-test-deps:
// ffmpeg): ffprobe's codec, pixel format, frame count, rate, duration and colour tags; the
// MP4's box order (moov before mdat); every decoded frame against the PNG render of the same
// frame (PSNR); WebM VP9 with and without alpha; interrupted renders; bad requests. Skipped
// only when this keybake has no video outputs or ffprobe/ffmpeg are truly missing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "render/image_files.h"
#include "samples/figure/figure.h"
#include "tests/render/video_check.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

#define KB_NEED_VIDEO_TOOLS()                                                              \
    do {                                                                                   \
        if (!test::keybake_has_video())                                                    \
            GTEST_SKIP() << "this keybake is built without video (FFmpeg's libraries)";    \
        if (!test::have_tool("ffprobe") || !test::have_tool("ffmpeg"))                     \
            GTEST_SKIP() << "ffprobe/ffmpeg not installed (scripts/install-test-deps.sh)"; \
    } while (0)

std::string write_poses(const std::string& name, const std::vector<Mesh>& poses) {
    std::string dir = test::scratch_dir(name);
    for (size_t k = 0; k < poses.size(); ++k) {
        char file[32];
        std::snprintf(file, sizeof file, "/pose_%02zu.ply", k + 1);
        test::write_test_ply(dir + file, poses[k]);
    }
    return dir;
}

// The sample's character: 11 keyframes waving, coloured.
const std::string& wave_dir() {
    static std::string dir = write_poses("video_wave", make_figure_poses({}));
    return dir;
}

// A walking character, 5 keyframes.
const std::string& walk_dir() {
    static std::string dir = [] {
        FigureOptions o;
        o.motion = FigureOptions::Motion::walk;
        o.keyframes = 5;
        return write_poses("video_walk", make_figure_poses(o));
    }();
    return dir;
}

nlohmann::json render_ok(std::vector<std::string> args) {
    args.insert(args.begin(), "render");
    args.push_back("--json");
    args.push_back("-q");
    auto r = run_keybake(args);
    EXPECT_EQ(r.code, 0) << r.err;
    if (r.code != 0) return {};
    return nlohmann::json::parse(r.out);
}

// Renders `args` to `video` and to PNG frames beside it, and compares every decoded frame
// with its PNG: PSNR over the RGB channels, each frame at least `min_db`.
void expect_video_matches_pngs(const std::string& dir, const std::string& video,
                               const std::vector<std::string>& args, int width, int height,
                               double min_db = 35) {
    std::vector<std::string> a = {"-o",       dir + "/" + video,
                                  "--width",  std::to_string(width),
                                  "--height", std::to_string(height)};
    a.insert(a.end(), args.begin(), args.end());
    auto j = render_ok(a);
    ASSERT_FALSE(j.is_null());
    a[1] = dir + "/png/f_%04d.png";
    auto p = render_ok(a);
    ASSERT_FALSE(p.is_null());
    std::vector<Image> frames = test::decode_video_rgb(dir + "/" + video, width, height);
    ASSERT_EQ(frames.size(), p["outputs"].size()) << "one decoded frame per rendered frame";
    ASSERT_EQ(int64_t(frames.size()), j["frames"].get<int64_t>());
    double worst = 1e9;
    for (size_t i = 0; i < frames.size(); ++i) {
        Image png = read_image(p["outputs"][i].get<std::string>());
        double db = test::psnr_rgb(frames[i], png);
        worst = std::min(worst, db);
        EXPECT_GE(db, min_db) << video << " frame " << i;
    }
    std::printf("%s: %zu frames, worst PSNR %.2f dB\n", video.c_str(), frames.size(), worst);
}

TEST(Video, Mp4IsH264Yuv420pBt709WithEveryFrameAtTheExactRateAndIndexFirst) {
    KB_NEED_VIDEO_TOOLS();
    std::string dir = test::scratch_dir("video_mp4");
    auto j = render_ok({wave_dir(), "-o", dir + "/wave.mp4", "--width", "320", "--height", "240"});
    ASSERT_EQ(j["frames"], 61);
    EXPECT_EQ(j["video"]["codec"], "h264");
    EXPECT_EQ(j["video"]["frame_rate"], "30/1");
    EXPECT_EQ(j["outputs"], nlohmann::json::array({dir + "/wave.mp4"}));
    test::VideoProbe v = test::probe_video(dir + "/wave.mp4");
    EXPECT_EQ(v.codec, "h264");
    EXPECT_EQ(v.pix_fmt, "yuv420p");
    EXPECT_EQ(v.frames, 61);
    EXPECT_EQ(v.r_frame_rate, "30/1");
    EXPECT_EQ(v.avg_frame_rate, "30/1");
    EXPECT_EQ(v.width, 320);
    EXPECT_EQ(v.height, 240);
    EXPECT_EQ(v.color_range, "tv");
    EXPECT_EQ(v.color_space, "bt709");
    EXPECT_EQ(v.color_primaries, "bt709");
    EXPECT_EQ(v.color_transfer, "bt709");
    // Duration exactly 61 / 30 s, in the stream's own time base.
    EXPECT_EQ(v.duration_ts * v.tb_num * 30, 61 * v.tb_den)
        << v.duration_ts << " in 1/" << v.tb_den;
    EXPECT_NEAR(v.duration, 61.0 / 30, 1e-6);
    // +faststart: the index (moov) before the media data (mdat).
    std::vector<std::string> boxes = test::mp4_top_level_boxes(dir + "/wave.mp4");
    auto at = [&](const char* t) {
        return std::find(boxes.begin(), boxes.end(), t) - boxes.begin();
    };
    ASSERT_LT(at("moov"), int64_t(boxes.size())) << testing::PrintToString(boxes);
    ASSERT_LT(at("mdat"), int64_t(boxes.size())) << testing::PrintToString(boxes);
    EXPECT_LT(at("moov"), at("mdat")) << testing::PrintToString(boxes);
    EXPECT_EQ(boxes.front(), "ftyp");
    // No temporary left beside it.
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".kbtmp"), std::string::npos) << e.path();
}

TEST(Video, RatesAreExactRationalsAndFrameCountsExact) {
    KB_NEED_VIDEO_TOOLS();
    struct Case {
        const char* fps;
        int num, den;
        const char* ext;
    };
    const Case cases[] = {{"29.97", 30000, 1001, "mp4"}, {"23.976", 24000, 1001, "mp4"},
                          {"24", 24, 1, "mp4"},          {"25", 25, 1, "mov"},
                          {"30", 30, 1, "mp4"},          {"60", 60, 1, "mp4"},
                          {"59.94", 60000, 1001, "mov"}};
    std::string dir = test::scratch_dir("video_rates");
    for (const Case& c : cases) {
        std::string out = dir + "/r_" + std::string(c.fps) + "." + c.ext;
        auto j = render_ok({walk_dir(), "-o", out, "--width", "64", "--height", "48", "--fps",
                            c.fps, "--samples", "1"});
        ASSERT_FALSE(j.is_null());
        const int64_t n = j["frames"];
        const std::string rate = std::to_string(c.num) + "/" + std::to_string(c.den);
        EXPECT_EQ(j["video"]["frame_rate"], rate);
        test::VideoProbe v = test::probe_video(out);
        EXPECT_EQ(v.frames, n) << out;
        EXPECT_EQ(v.r_frame_rate, rate) << out;
        EXPECT_EQ(v.avg_frame_rate, rate) << out;
        // duration_ts * tb == n * den / num, exactly.
        EXPECT_EQ(v.duration_ts * v.tb_num * c.num, n * c.den * v.tb_den)
            << out << ": " << v.duration_ts << " x " << v.tb_num << "/" << v.tb_den;
        EXPECT_NEAR(v.duration, double(n) * c.den / c.num, 1e-6) << out;
    }
}

TEST(Video, EveryDecodedFrameMatchesThePngRender) {
    KB_NEED_VIDEO_TOOLS();
    std::string dir = test::scratch_dir("video_psnr");
    expect_video_matches_pngs(dir, "wave.mp4", {wave_dir()}, 320, 240);
}

TEST(Video, TurntablesMatchThePngRender) {
    KB_NEED_VIDEO_TOOLS();
    std::string dir = test::scratch_dir("video_turntable");
    expect_video_matches_pngs(dir, "turn.mp4", {walk_dir(), "--turntable", "24", "--pose", "2"},
                              256, 192);
    std::string dir2 = test::scratch_dir("video_turntable_animate");
    expect_video_matches_pngs(dir2, "turn.mp4", {walk_dir(), "--turntable", "30", "--animate"}, 256,
                              192);
}

TEST(Video, WebmVp9MatchesThePngRender) {
    KB_NEED_VIDEO_TOOLS();
    std::string dir = test::scratch_dir("video_webm");
    expect_video_matches_pngs(dir, "wave.webm", {wave_dir(), "--fps", "24"}, 320, 240);
    test::VideoProbe v = test::probe_video(dir + "/wave.webm");
    EXPECT_EQ(v.codec, "vp9");
    EXPECT_EQ(v.pix_fmt, "yuv420p");
    EXPECT_EQ(v.frames, 49);  // 2 s at 24 fps
    EXPECT_EQ(v.r_frame_rate, "24/1");
    EXPECT_EQ(v.color_space, "bt709");
    EXPECT_EQ(v.color_range, "tv");
    EXPECT_NEAR(v.format_duration, 49.0 / 24, 0.001);  // WebM times are in milliseconds
}

TEST(Video, TransparentWebmCarriesTheAlphaOfThePngRender) {
    KB_NEED_VIDEO_TOOLS();
    std::string dir = test::scratch_dir("video_alpha");
    const std::vector<std::string> common = {wave_dir(),    "--width",  "160",
                                             "--height",    "120",      "--background",
                                             "transparent", "--frames", "20:26"};
    std::vector<std::string> a = common;
    a.insert(a.end(), {"-o", dir + "/a.webm"});
    auto j = render_ok(a);
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["video"]["pix_fmt"], "yuva420p");
    test::VideoProbe v = test::probe_video(dir + "/a.webm");
    EXPECT_EQ(v.alpha_mode, "1");
    EXPECT_EQ(v.frames, 6);
    std::vector<std::string> p = common;
    p.insert(p.end(), {"-o", dir + "/png/f_%02d.png"});
    auto pj = render_ok(p);
    ASSERT_FALSE(pj.is_null());
    std::vector<Image> frames = test::decode_video_alpha(dir + "/a.webm", 160, 120);
    ASSERT_EQ(frames.size(), 6u);
    for (size_t i = 0; i < frames.size(); ++i) {
        Image png = read_image(pj["outputs"][i].get<std::string>());
        ASSERT_EQ(png.channels, 4);
        size_t differ = 0;
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x)
                differ += std::abs(int(frames[i].at(x, y)[0]) - int(png.at(x, y)[3])) > 48;
        EXPECT_LT(differ, size_t(160 * 120 / 100)) << "frame " << i << ": alpha differs";
    }
}

TEST(Video, AFarmSliceWritesOnlyItsFrames) {
    KB_NEED_VIDEO_TOOLS();
    std::string dir = test::scratch_dir("video_slice");
    expect_video_matches_pngs(dir, "slice.mp4", {wave_dir(), "--frames", "10:20"}, 160, 120);
    EXPECT_EQ(test::probe_video(dir + "/slice.mp4").frames, 10);
}

TEST(Video, BadRequestsAreExitTwoWithOneMessage) {
    if (!test::keybake_has_video()) GTEST_SKIP() << "built without video";
    std::string out = test::scratch_dir("video_usage");
    struct Case {
        std::vector<std::string> args;
        const char* message;
    };
    const Case cases[] = {
        {{"-o", out + "/a.mp4", "--crf", "52"}, "--crf 52: h264 takes 0 to 51"},
        {{"-o", out + "/a.webm", "--crf", "-1"}, "--crf -1: vp9 takes 0 to 63"},
        {{"-o", out + "/a.mp4", "--video-codec", "h265"}, "--video-codec h265"},
        {{"-o", out + "/a.webm", "--video-codec", "h264"}, "takes vp9"},
        {{"-o", out + "/a.mov", "--video-codec", "vp9"}, "takes h264"},
        {{"-o", out + "/a.mp4", "--width", "321", "--height", "240"},
         "needs an even width and height; use --width 320 or 322"},
        {{"-o", out + "/a.mov", "--height", "101"}, "use --height 100 or 102"},
        {{"-o", out + "/a.mp4", "--background", "transparent"},
         "--background transparent: h264 in .mp4 has no alpha channel; alpha needs -o anim.webm"},
        {{"-o", out + "/f_%d.png", "--crf", "20"}, "--crf is for video outputs"},
        {{"-o", out + "/a.gif", "--video-codec", "vp9"}, "--video-codec is for video outputs"},
        {{"-o", out + "/a.mp4", "--fps", "29.9713"}, "--fps 29.9713: a video's frame rate"},
        {{"-o", out + "/a.mp4", "--label", "{fram}"}, "unknown placeholder {fram}"},
        {{"-o", out + "/a.mp4", "--label", "{frame"}, "without its '}'"},
        {{"-o", out + "/a.mp4", "--label-corner", "middle"}, "--label-corner"},
        {{"-o", out + "/a.mp4", "--html", out + "/r.txt"}, "the review page is a .html file"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {"render", walk_dir()};
        args.insert(args.end(), c.args.begin(), c.args.end());
        auto r = run_keybake(args);
        EXPECT_EQ(r.code, 2) << testing::PrintToString(c.args) << r.err;
        EXPECT_EQ(r.err.rfind("Error: ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one message: " << r.err;
    }
    EXPECT_TRUE(fs::is_empty(out));
}

TEST(Video, PeakMemoryDoesNotGrowWithFrameCount) {
    KB_NEED_VIDEO_TOOLS();
    // 61 and 601 frames of a 20k-vertex character at 320x180 into one MP4: frames go through
    // a bounded queue to the encoder, so the longer run holds no more than the shorter one
    // (x264's lookahead, a few frames, is full by frame 61).
    static std::string dir = [] {
        FigureOptions o;
        o.keyframes = 3;
        o.target_vertices = 20000;
        return write_poses("video_memory_poses", make_figure_poses(o));
    }();
    auto run = [&](const char* fps) {
        std::string out = test::scratch_dir(std::string("video_memory_") + fps);
        auto r = run_keybake({"render", dir, "-o", out + "/m.mp4", "--fps", fps, "--width", "320",
                              "--height", "180", "--samples", "1", "-q"});
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(test::probe_video(out + "/m.mp4").frames, std::stoll(fps) * 4 / 10 + 1);
        fs::remove_all(out);
        return r.max_rss_kib;
    };
    long small = run("150"), large = run("1500");  // 61 vs 601 frames
    EXPECT_GT(small, 0);
    EXPECT_LT(std::abs(large - small), 16 * 1024) << small << " KiB vs " << large << " KiB";
}

// A running keybake, stopped by the test.
struct Background {
    pid_t pid = -1;
    Background(const std::vector<std::string>& args, const std::string& err) {
        pid = fork();
        if (pid == 0) {
            FILE* f = std::freopen(err.c_str(), "w", stderr);
            (void)f;
            std::vector<std::string> copy = args;
            std::vector<char*> argv;
            std::string exe = KEYBAKE_EXE;
            argv.push_back(exe.data());
            for (auto& a : copy) argv.push_back(a.data());
            argv.push_back(nullptr);
            execv(exe.c_str(), argv.data());
            _exit(127);
        }
    }
    int wait() {
        int status = 0;
        waitpid(pid, &status, 0);
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    ~Background() {
        if (pid > 0) {
            kill(pid, SIGKILL);
            waitpid(pid, nullptr, 0);
        }
    }
};

class VideoInterrupted : public ::testing::TestWithParam<int> {};

TEST_P(VideoInterrupted, LeavesNoPartialVideoNoTemporaryAndThePreviousOne) {
    KB_NEED_VIDEO_TOOLS();
    const int sig = GetParam();
    static std::string poses = [] {
        FigureOptions o;
        o.keyframes = 3;
        o.target_vertices = 20000;
        return write_poses("video_int_poses", make_figure_poses(o));
    }();
    std::string dir = test::scratch_dir(std::string("video_int_") + (sig == SIGINT ? "i" : "t"));
    test::write_file(dir + "/anim.mp4", "the previous video");  // must survive the interruption
    // 1201 frames at 640x360, lossless (--crf 0: frames of tens of kB, so the file grows as
    // it is written, past libavformat's 32 kB buffer): the signal comes while the video is
    // written, once the encoder has put frames into the temporary file.
    Background job({"render", poses, "-o", dir + "/anim.mp4", "--width", "640", "--height", "360",
                    "--fps", "3000", "--crf", "0", "-q"},
                   dir + ".stderr");
    auto start = std::chrono::steady_clock::now();
    for (bool writing = false; !writing;) {
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120));
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec))
            writing =
                writing || (e.path().filename().string().find(".kbtmp") != std::string::npos &&
                            e.file_size(ec) > 200000);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(job.pid, sig);
    const int code = job.wait();
    std::string message = test::read_file(dir + ".stderr");
    EXPECT_EQ(code, 128 + sig) << message;
    EXPECT_NE(message.find("Interrupted"), std::string::npos) << message;
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"anim.mp4"}) << "no temporary left behind";
    EXPECT_EQ(test::read_file(dir + "/anim.mp4"), "the previous video");
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, VideoInterrupted, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& param_info) {
                             return std::string(param_info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

}  // namespace
}  // namespace kb

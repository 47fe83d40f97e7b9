// The review page (--html, #14) in a real browser: Debian's chromium, headless, with the
// network off (every host name unresolvable, a file:// URL), loads the page, plays the video
// and its inline script writes what the <video> element reports into the DOM (duration,
// frames = duration x fps, size, decoded frames; the last frame seeked to), which the test
// reads from --dump-dom; a screenshot of the page is taken and looked at. A PNG sequence's
// page is a flipbook that preloads every frame. Skipped only when chromium is missing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "render/image_files.h"
#include "samples/figure/figure.h"
#include "tests/render/video_check.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

std::string chromium() {
    for (const char* name : {"chromium", "chromium-browser"})
        if (test::have_tool(name)) return name;
    return "";
}

// chromium --headless with no network: the page's DOM after it ran, or a screenshot.
std::string headless(const std::string& page, const std::string& what, const std::string& tmp) {
    std::string cmd = "timeout 90 " + chromium() +
                      " --headless=new --no-sandbox --disable-gpu --no-first-run"
                      " --user-data-dir=" +
                      test::shell_quote(tmp + "/profile") +
                      " --host-resolver-rules='MAP * ~NOTFOUND' --proxy-server='127.0.0.1:9'"
                      " --autoplay-policy=no-user-gesture-required --virtual-time-budget=8000"
                      " --window-size=1100,1300 " +
                      what + " " + test::shell_quote("file://" + fs::absolute(page).string()) +
                      " 2>/dev/null";
    return test::command_output(cmd);
}

// data-* attributes of <p id="media-info"> in the dumped DOM.
std::map<std::string, std::string> media_info(const std::string& dom) {
    std::map<std::string, std::string> info;
    std::smatch m;
    if (!std::regex_search(dom, m, std::regex("<p id=\"media-info\"([^>]*)>"))) return info;
    std::string attrs = m[1];
    std::regex attr("data-([a-z-]+)=\"([^\"]*)\"");
    for (auto it = std::sregex_iterator(attrs.begin(), attrs.end(), attr);
         it != std::sregex_iterator(); ++it)
        info[(*it)[1]] = (*it)[2];
    return info;
}

const std::string& wave_dir() {
    static std::string dir = [] {
        std::vector<Mesh> poses = make_figure_poses({});
        std::string d = test::scratch_dir("review_wave");
        for (size_t k = 0; k < poses.size(); ++k)
            test::write_test_ply(d + "/wave_" + std::to_string(k + 10) + ".ply", poses[k]);
        return d;
    }();
    return dir;
}

void expect_offline_page(const std::string& html) {
    std::string text = test::read_file(html);
    EXPECT_EQ(text.find("http://"), std::string::npos);
    EXPECT_EQ(text.find("https://"), std::string::npos);
    EXPECT_EQ(text.find("src=\"/"), std::string::npos) << "outputs by relative paths";
}

TEST(VideoReviewPage, ChromiumPlaysTheVideoOfflineAndReportsDurationAndFrames) {
    if (!test::keybake_has_video()) GTEST_SKIP() << "built without video";
    if (chromium().empty()) GTEST_SKIP() << "chromium not installed (install-test-deps.sh)";
    std::string dir = test::scratch_dir("review_video");
    for (const char* fps : {"30", "29.97"}) {
        std::string out = dir + "/" + fps;
        auto r = run_keybake({"render",
                              wave_dir(),
                              "-o",
                              out + "/turn table.mp4",
                              "--turntable",
                              "48",
                              "--animate",
                              "--fps",
                              fps,
                              "--width",
                              "320",
                              "--height",
                              "240",
                              "--contact-sheet",
                              out + "/sheet.png",
                              "--html",
                              out + "/review.html",
                              "--label",
                              "{frame} {pose}",
                              "--json",
                              "-q"});
        ASSERT_EQ(r.code, 0) << r.err;
        auto j = nlohmann::json::parse(r.out);
        EXPECT_EQ(j["outputs"].back(), out + "/review.html");
        expect_offline_page(out + "/review.html");
        std::map<std::string, std::string> info =
            media_info(headless(out + "/review.html", "--dump-dom", dir));
        ASSERT_EQ(info["ready"], "yes") << testing::PrintToString(info);
        EXPECT_EQ(info.count("error"), 0u) << info["error"];
        EXPECT_EQ(info["frames"], "48") << fps;
        const double rate = std::string(fps) == "30" ? 30 : 30000.0 / 1001;
        EXPECT_NEAR(std::stod(info["duration"]), 48 / rate, 1e-5);
        EXPECT_EQ(info["width"], "320");
        EXPECT_EQ(info["height"], "240");
        EXPECT_EQ(info["playing"], "yes");
        EXPECT_GT(std::stoi(info["decoded-frames"]), 0);
        // The seek to the last frame runs in real time, which headless Chromium's virtual
        // clock does not wait for: checked when it finished in time.
        if (info.count("seeked-to")) {
            EXPECT_NEAR(std::stod(info["seeked-to"]), 47.5 / rate, 0.02) << "the last frame";
        }
    }

    // The screenshot: the page as a person sees it (the player, the sheet, the summary).
    std::string shot = dir + "/shot.png";
    headless(dir + "/30/review.html", "--screenshot=" + test::shell_quote(shot), dir);
    ASSERT_TRUE(fs::exists(shot));
    Image image = read_image(shot);
    EXPECT_EQ(image.width, 1100);
    // Not one flat colour: the page's dark background, the character, the text.
    size_t bright = 0, dark = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = image.at(x, y);
            bright += p[0] > 180 && p[1] > 180;
            dark += p[0] < 50 && p[1] < 50 && p[2] < 60;
        }
    EXPECT_GT(bright, 1000u);
    EXPECT_GT(dark, size_t(image.width) * image.height / 4);
}

TEST(VideoReviewPage, WebmAndPngFlipbookPagesLoadOffline) {
    if (chromium().empty()) GTEST_SKIP() << "chromium not installed (install-test-deps.sh)";
    std::string dir = test::scratch_dir("review_png");
    auto r =
        run_keybake({"render", wave_dir(), "-o", dir + "/frames/f_%03d.png", "--width", "160",
                     "--height", "120", "--frames", "0:12", "--html", dir + "/page/r.html", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    expect_offline_page(dir + "/page/r.html");
    EXPECT_NE(test::read_file(dir + "/page/r.html").find("\"../frames/f_000.png\""),
              std::string::npos);
    auto info = media_info(headless(dir + "/page/r.html", "--dump-dom", dir));
    EXPECT_EQ(info["ready"], "yes") << testing::PrintToString(info);
    EXPECT_EQ(info["frames"], "12");
    if (!test::keybake_has_video()) return;
    r = run_keybake({"render", wave_dir(), "-o", dir + "/w.webm", "--width", "160", "--height",
                     "120", "--html", dir + "/w.html", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    info = media_info(headless(dir + "/w.html", "--dump-dom", dir));
    ASSERT_EQ(info["ready"], "yes") << testing::PrintToString(info);
    EXPECT_EQ(info["frames"], "61");
    EXPECT_EQ(info["playing"], "yes");
}

}  // namespace
}  // namespace kb

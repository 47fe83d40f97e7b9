// Text in images (#14): --label burned into PNG, GIF and video frames, its placeholders, the
// contact sheet's captions through FreeType (non-ASCII and lower case as given), and a
// missing font.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "render/contact_sheet.h"
#include "render/image_files.h"
#include "render/label_template.h"
#include "samples/figure/figure.h"
#include "tests/render/video_check.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

const std::string& walk_dir() {
    static std::string dir = [] {
        FigureOptions o;
        o.motion = FigureOptions::Motion::walk;
        o.keyframes = 5;
        std::vector<Mesh> poses = make_figure_poses(o);
        std::string d = test::scratch_dir("label_walk");
        for (size_t k = 0; k < poses.size(); ++k)
            test::write_test_ply(d + "/walk_" + std::to_string(k) + ".ply", poses[k]);
        return d;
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

struct Box {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    size_t pixels = 0;
};
// Where two images differ (any RGB channel by more than 2).
Box differences(const Image& a, const Image& b) {
    Box box;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            bool d = false;
            for (int c = 0; c < 3; ++c) d = d || std::abs(a.at(x, y)[c] - b.at(x, y)[c]) > 2;
            if (!d) continue;
            ++box.pixels;
            box.x0 = std::min(box.x0, x), box.y0 = std::min(box.y0, y);
            box.x1 = std::max(box.x1, x), box.y1 = std::max(box.y1, y);
        }
    return box;
}

TEST(Label, PlaceholdersExpandAndBadOnesAreNamed) {
    LabelFields f;
    f.frame = 42;
    f.frames = 61;
    f.time = 1.4;
    f.scheme = "bezier2";
    f.pose = "wave_08.ply";
    f.key = 7;
    std::string out, error;
    ASSERT_TRUE(
        expand_label("{frame}/{frames} t={time} {scheme} {pose} {key} {{x}}", &f, out, error));
    EXPECT_EQ(out, "42/61 t=1.400 bezier2 wave_08.ply key 7 {x}");
    f.key = -1;
    ASSERT_TRUE(expand_label("[{key}] é {pose}", &f, out, error));
    EXPECT_EQ(out, "[] é wave_08.ply");
    EXPECT_FALSE(expand_label("{nope}", nullptr, out, error));
    EXPECT_EQ(error, "unknown placeholder {nope}");
    EXPECT_FALSE(expand_label("a } b", nullptr, out, error));
    EXPECT_FALSE(expand_label("{frame", nullptr, out, error));
}

TEST(Label, DrawnInItsCornerOnPngGifAndVideoOnly) {
    std::string dir = test::scratch_dir("label_corner");
    const std::vector<std::string> common = {walk_dir(), "--width",  "320", "--height",
                                             "240",      "--frames", "6:9"};
    auto with = [&](std::vector<std::string> more) {
        std::vector<std::string> a = common;
        a.insert(a.end(), more.begin(), more.end());
        return render_ok(a);
    };
    with({"-o", dir + "/plain_%d.png"});
    auto j = with({"-o", dir + "/label_%d.png", "--label", "frame {frame} {time}s {pose} {key}"});
    ASSERT_FALSE(j.is_null());
    EXPECT_NE(j["font"].get<std::string>().find(".ttf"), std::string::npos);
    with({"-o", dir + "/tr_%d.png", "--label", "frame {frame}", "--label-corner", "top-right"});
    for (int f = 6; f < 9; ++f) {
        Image plain = read_image(dir + "/plain_" + std::to_string(f) + ".png");
        Box bl = differences(plain, read_image(dir + "/label_" + std::to_string(f) + ".png"));
        EXPECT_GT(bl.pixels, 500u) << "frame " << f;
        // Bottom left: within the lowest sixth and the left 90 %.
        EXPECT_GE(bl.y0, 240 * 5 / 6) << f;
        EXPECT_LE(bl.x0, 16) << f;
        Box tr = differences(plain, read_image(dir + "/tr_" + std::to_string(f) + ".png"));
        EXPECT_GT(tr.pixels, 200u);
        EXPECT_LE(tr.y1, 240 / 6) << f;
        EXPECT_GE(tr.x1, 320 - 16) << f;
    }
    // Different frames, different text: frame 6 and 7's labels differ.
    Image l6 = read_image(dir + "/label_6.png"), l7 = read_image(dir + "/label_7.png");
    Image p6 = read_image(dir + "/plain_6.png");
    EXPECT_GT(differences(l6, l7).pixels, differences(p6, read_image(dir + "/plain_7.png")).pixels);

    // The GIF: its first frame carries the label in the same corner (the GIF's palette,
    // chosen per frame, moves other pixels a little: counted apart, with more slack).
    with({"-o", dir + "/plain.gif"});
    with({"-o", dir + "/label.gif", "--label", "frame {frame} {time}s {pose} {key}"});
    // In the label's corner the labelled GIF's first frame is the labelled PNG, the plain
    // GIF the plain PNG (mean difference over the corner).
    auto corner_mad = [](const Image& a, const Image& b) {
        double sum = 0;
        size_t n = 0;
        for (int y = 240 * 5 / 6; y < 240; ++y)
            for (int x = 0; x < 160; ++x, ++n)
                for (int c = 0; c < 3; ++c) sum += std::abs(a.at(x, y)[c] - b.at(x, y)[c]);
        return sum / double(3 * n);
    };
    Image gp = read_image(dir + "/plain.gif"), gl = read_image(dir + "/label.gif");
    Image pl = read_image(dir + "/label_6.png");
    EXPECT_LT(corner_mad(gl, pl) * 3, corner_mad(gl, p6));
    EXPECT_LT(corner_mad(gp, p6) * 3, corner_mad(gp, pl));

    // The video: every decoded frame is its labelled PNG (PSNR), the label included.
    if (!test::keybake_has_video() || !test::have_tool("ffmpeg")) return;
    with({"-o", dir + "/label.mp4", "--label", "frame {frame} {time}s {pose} {key}"});
    std::vector<Image> frames = test::decode_video_rgb(dir + "/label.mp4", 320, 240);
    ASSERT_EQ(frames.size(), 3u);
    for (int f = 6; f < 9; ++f) {
        Image labelled = read_image(dir + "/label_" + std::to_string(f) + ".png");
        EXPECT_GE(test::psnr_rgb(frames[size_t(f - 6)], labelled), 35) << f;
        EXPECT_GT(test::psnr_rgb(frames[size_t(f - 6)], labelled),
                  test::psnr_rgb(frames[size_t(f - 6)],
                                 read_image(dir + "/plain_" + std::to_string(f) + ".png")));
    }
}

TEST(Label, AMissingFontIsExitThreeNamingIt) {
    std::string dir = test::scratch_dir("label_nofont");
    setenv("KEYBAKE_FONT", "/nonexistent/NoSuchFont.ttf", 1);
    auto r = run_keybake({"render", walk_dir(), "-o", dir + "/f_%d.png", "--label", "{frame}"});
    auto s = run_keybake({"render", walk_dir(), "--contact-sheet", dir + "/sheet.png"});
    unsetenv("KEYBAKE_FONT");
    EXPECT_EQ(r.code, 3) << r.err;
    // The one message (under ASan, LeakSanitizer's "Suppressions used" report follows it: the
    // renderer plugin, OSMesa, was loaded before the font was looked for).
    EXPECT_EQ(r.err.substr(0, r.err.find('\n') + 1),
              "Error: KEYBAKE_FONT=/nonexistent/NoSuchFont.ttf: no such font file (labels and "
              "contact sheets need a TrueType font)\n")
        << r.err;
    EXPECT_EQ(r.err.find("Error:", 1), std::string::npos) << r.err;
    EXPECT_EQ(s.code, 3) << s.err;
    EXPECT_TRUE(fs::is_empty(dir));
    // Without labels or a sheet no font is needed.
    setenv("KEYBAKE_FONT", "/nonexistent/NoSuchFont.ttf", 1);
    auto ok = run_keybake({"render", walk_dir(), "-o", dir + "/f_%d.png", "--frames", "0:1",
                           "--width", "32", "--height", "32"});
    unsetenv("KEYBAKE_FONT");
    EXPECT_EQ(ok.code, 0) << ok.err;
}

// Contact-sheet captions as FreeType draws them: "é" is not "e", lower case is not upper case
// (the old 5x7 font folded both), the other cells' captions are unchanged.
TEST(ContactSheet, CaptionsShowNonAsciiNamesAndLowerCase) {
    std::vector<Mesh> poses = make_figure_poses([] {
        FigureOptions o;
        o.keyframes = 2;
        o.colors = false;
        return o;
    }());
    auto sheet_of = [&](const std::string& name, const std::string& first) {
        std::string d = test::scratch_dir(name);
        test::write_test_ply(d + "/" + first, poses[0]);
        test::write_test_ply(d + "/z_last.ply", poses[1]);
        std::string out = d + "/out/sheet.png";
        render_ok({d + "/" + first, d + "/z_last.ply", "--contact-sheet", out, "--sheet-cell",
                   "160x120", "--background", "#202020"});
        return read_image(out);
    };
    Image accent = sheet_of("sheet_accent", "pose_\xc3\xa9t\xc3\xa9.ply");  // pose_été
    Image plain = sheet_of("sheet_plain", "pose_ete.ply");
    Image upper = sheet_of("sheet_upper", "POSE_ETE.ply");
    ContactSheetSettings s;
    s.cell_width = 160;
    s.cell_height = 120;
    ContactSheetLayout layout = contact_sheet_layout(2, s);
    ASSERT_EQ(accent.width, layout.width);
    auto caption_diff = [&](const Image& a, const Image& b, int k) {
        size_t n = 0;
        int x0 = layout.cell_x(k, 160), y0 = layout.cell_y(k, 120) + 120;
        for (int y = y0; y < y0 + layout.label_height; ++y)
            for (int x = x0; x < x0 + 160; ++x)
                for (int c = 0; c < 3; ++c) n += std::abs(a.at(x, y)[c] - b.at(x, y)[c]) > 16;
        return n;
    };
    EXPECT_GT(caption_diff(accent, plain, 0), 10u) << "the accents are drawn";
    EXPECT_GT(caption_diff(upper, plain, 0), 30u) << "lower case is kept";
    EXPECT_EQ(caption_diff(accent, plain, 1), 0u) << "the other caption is the same";
    // Ink in the caption rows: the text is there.
    size_t ink = 0;
    int x0 = layout.cell_x(0, 160), y0 = layout.cell_y(0, 120) + 120;
    for (int y = y0; y < y0 + layout.label_height; ++y)
        for (int x = x0; x < x0 + 160; ++x) ink += accent.at(x, y)[0] > 128;
    EXPECT_GT(ink, 40u);
}

}  // namespace
}  // namespace kb

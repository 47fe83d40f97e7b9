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
#include "render/label_text.h"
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

// UTF-8 to code points (OpenImageIO 2.4's decoder kept only a character's last byte, so
// "é" was drawn as ")"); a byte that is not part of a well-formed sequence is U+FFFD.
TEST(TextPainter, Utf8IsDecodedToItsCodePoints) {
    using cps = std::vector<char32_t>;
    EXPECT_EQ(utf8_code_points("caf\xc3\xa9 \xe2\x80\xa6 \xce\xa9\xd0\xbc \xf0\x9f\x98\x80"),
              (cps{'c', 'a', 'f', 0xE9, ' ', 0x2026, ' ', 0x3A9, 0x43C, ' ', 0x1F600}));
    EXPECT_EQ(utf8_code_points(""), cps{});
    EXPECT_EQ(utf8_code_points("a\xff"
                               "b"),
              (cps{'a', 0xFFFD, 'b'}));
    EXPECT_EQ(utf8_code_points("\x80"
                               "a"),
              (cps{0xFFFD, 'a'}))
        << "a stray continuation byte";
    EXPECT_EQ(utf8_code_points("x\xe2\x80"), (cps{'x', 0xFFFD})) << "cut short";
    EXPECT_EQ(utf8_code_points("\xe2\x80z"), (cps{0xFFFD, 'z'})) << "cut short before z";
    EXPECT_EQ(utf8_code_points("\xed\xa0\x80"), cps{0xFFFD}) << "a surrogate";
    EXPECT_EQ(utf8_code_points("\xc0\xaf"), cps{0xFFFD}) << "an overlong '/'";
    EXPECT_EQ(utf8_code_points("\xf4\x90\x80\x80"), cps{0xFFFD}) << "past U+10FFFF";
}

// The glyphs drawn are the characters': "é" is "e" with ink above it, "…" three dots on the
// baseline, "Ω" is not ")" (what OpenImageIO 2.4 drew for each of them).
TEST(TextPainter, AccentedAndNonLatinCharactersAreDrawnAsTheirGlyphs) {
    const TextPainter text(find_label_font());
    const int size = 32, baseline = 40;
    const float white[4] = {1, 1, 1, 1};
    auto drawn = [&](const std::string& s) {
        Image image(96, 56, 4);
        text.draw(image, 8, baseline, s, size, white);
        return image;
    };
    auto inked = [](const Image& image, int x, int y) { return image.at(x, y)[0] > 96; };
    auto top_row = [&](const Image& image) {
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                if (inked(image, x, y)) return y;
        return image.height;
    };
    const Image e = drawn("e"), e_acute = drawn("\xc3\xa9"), paren = drawn(")");
    const int e_top = top_row(e);
    ASSERT_LT(e_top, baseline);
    size_t above = 0, below_differ = 0, e_ink = 0;
    for (int y = 0; y < e.height; ++y)
        for (int x = 0; x < e.width; ++x) {
            if (y < e_top - 1) above += inked(e_acute, x, y);
            if (y >= e_top) below_differ += inked(e_acute, x, y) != inked(e, x, y);
            e_ink += inked(e, x, y);
        }
    EXPECT_GT(above, 10u) << "the accent is drawn above the e";
    EXPECT_LE(below_differ, e_ink / 20) << "below it, the e";
    EXPECT_GT(differences(drawn("\xce\xa9"), paren).pixels, 40u) << "Omega is not ')'";
    EXPECT_GT(differences(e_acute, paren).pixels, 40u);
    // The ellipsis: three separate runs of ink columns, all in the rows just above the baseline.
    const Image dots = drawn("\xe2\x80\xa6");
    const int x_height = baseline - e_top;
    int runs = 0;
    bool in_run = false;
    for (int x = 0; x < dots.width; ++x) {
        bool any = false;
        for (int y = 0; y < dots.height; ++y) {
            if (!inked(dots, x, y)) continue;
            any = true;
            EXPECT_GE(y, baseline - x_height / 2) << "ink at row " << y << ", column " << x;
            EXPECT_LE(y, baseline + 1);
        }
        runs += any && !in_run;
        in_run = any;
    }
    EXPECT_EQ(runs, 3) << "three dots";
    // Measured as drawn: a caption cut with the ellipsis fits its width.
    const std::string cut = text.fit("a_very_long_name_that_does_not_fit", 15, 120);
    EXPECT_EQ(cut.substr(cut.size() - 3), "\xe2\x80\xa6");
    EXPECT_LE(text.width(cut, 15), 120);
    EXPECT_GT(text.width(cut, 15), 100);
}

// A contact sheet's caption too wide for its cell keeps the time and the end of the name,
// which tells keyframes apart ("wave_01", "wave_02"), and loses the middle of the name.
TEST(TextPainter, CaptionsAreCutInTheMiddleOfTheName) {
    const TextPainter text(find_label_font());
    const int width = 116;  // a 120-pixel cell
    const std::string a = text.fit_middle("wave_01", 15, width, " t=0.00");
    const std::string b = text.fit_middle("wave_02", 15, width, " t=0.20");
    EXPECT_EQ(a,
              "wa\xe2\x80\xa6"
              "01 t=0.00");
    EXPECT_EQ(b,
              "wa\xe2\x80\xa6"
              "02 t=0.20");
    EXPECT_LE(text.width(a, 15), width);
    EXPECT_EQ(text.fit_middle("wave_01", 15, 400, " t=0.00"), "wave_01 t=0.00") << "it fits";
    // Multi-byte characters are cut whole.
    const std::string c = text.fit_middle("\xce\xa9\xd0\xbc\xd0\xb5\xd0\xb3\xd0\xb0_02", 15,
                                          text.width("\xce\xa9\xd0\xbc\xe2\x80\xa6"
                                                     "02 t=2",
                                                     15),
                                          " t=2");
    EXPECT_EQ(c,
              "\xce\xa9\xd0\xbc\xe2\x80\xa6"
              "02 t=2");
    // Not even the time fits: the whole caption is cut at its end.
    const std::string d = text.fit_middle("wave_01", 15, 30, " t=0.00");
    EXPECT_LE(text.width(d, 15), 30);
    EXPECT_EQ(d.substr(d.size() - 3), "\xe2\x80\xa6");
}

}  // namespace
}  // namespace kb

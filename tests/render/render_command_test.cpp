// End to end: keybake render on generated characters, looked at through the pixels: framing,
// turntable geometry, alpha, colour vs clay, contact sheet, GIF, determinism, exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "render/contact_sheet.h"
#include "samples/figure/figure.h"
#include "tests/render/image_check.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

std::string write_poses(const std::string& name, const std::vector<Mesh>& poses) {
    std::string dir = test::scratch_dir(name);
    for (size_t k = 0; k < poses.size(); ++k) {
        char file[32];
        std::snprintf(file, sizeof file, "/pose_%02zu.ply", k + 1);
        test::write_test_ply(dir + file, poses[k]);
    }
    return dir;
}

// The sample's character: 11 keyframes waving, ~1500 vertices, coloured, Y up.
const std::string& wave_dir() {
    static std::string dir = write_poses("render_wave", make_figure_poses({}));
    return dir;
}

const std::string& clay_dir() {
    static std::string dir = [] {
        FigureOptions o;
        o.colors = false;
        o.keyframes = 5;
        return write_poses("render_clay", make_figure_poses(o));
    }();
    return dir;
}

// An L-shaped slab: asymmetric left to right, symmetric front to back (z -> -z), so the view
// from behind is the mirror image of the view from the front.
Mesh l_slab() {
    const float outline[6][2] = {{-0.5f, 0},    {0.5f, 0},     {0.5f, 0.3f},
                                 {-0.2f, 0.3f}, {-0.2f, 1.2f}, {-0.5f, 1.2f}};
    Mesh m;
    for (float z : {0.15f, -0.15f})
        for (auto& p : outline) m.positions.insert(m.positions.end(), {p[0], p[1], z});
    auto face = [&](std::initializer_list<uint32_t> v) {
        if (m.face_offsets.empty()) m.face_offsets.push_back(0);
        m.face_indices.insert(m.face_indices.end(), v);
        m.face_offsets.push_back(uint32_t(m.face_indices.size()));
    };
    face({0, 1, 2, 3, 4, 5});    // front, a concave hexagon
    face({11, 10, 9, 8, 7, 6});  // back
    for (uint32_t i = 0; i < 6; ++i) face({i, i + 6, (i + 1) % 6 + 6, (i + 1) % 6});
    return m;
}

const std::string& slab_dir() {
    static std::string dir = write_poses("render_slab", {l_slab(), l_slab()});
    return dir;
}

struct Coverage {
    int top = 1 << 30, bottom = -1, left = 1 << 30, right = -1;
    bool touches_border = false;
};

// Where the character is in an RGBA render on a transparent background.
Coverage coverage(const Image& image) {
    Coverage c;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            if (image.at(x, y)[3] == 0) continue;
            c.top = std::min(c.top, y);
            c.bottom = std::max(c.bottom, y);
            c.left = std::min(c.left, x);
            c.right = std::max(c.right, x);
            if (x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1)
                c.touches_border = true;
        }
    return c;
}

nlohmann::json render_ok(const std::vector<std::string>& args) {
    std::vector<std::string> all = {"render"};
    all.insert(all.end(), args.begin(), args.end());
    all.push_back("--json");
    all.push_back("--quiet");
    auto r = run_keybake(all);
    EXPECT_EQ(r.code, 0) << r.err;
    if (r.code != 0) return {};
    return nlohmann::json::parse(r.out);
}

TEST(RenderCommand, FramesTheWholeAnimationOnceWithoutClipping) {
    std::string out = test::scratch_dir("render_framing");
    auto j = render_ok({wave_dir(), "-o", out + "/f_%03d.png", "--width", "160", "--height", "120",
                        "--background", "transparent"});
    ASSERT_EQ(j["frames"], 61);
    ASSERT_EQ(j["outputs"].size(), 61u);
    EXPECT_EQ(j["gl_profile"], "core");
    EXPECT_NE(j["gl_version"].get<std::string>().find("Mesa"), std::string::npos);
    int lowest_feet = -1;
    for (const auto& path : j["outputs"]) {
        Image image = read_image(path.get<std::string>());
        ASSERT_EQ(image.channels, 4);
        Coverage c = coverage(image);
        ASSERT_GE(c.bottom, 0) << path << ": nothing drawn";
        EXPECT_FALSE(c.touches_border) << path;
        EXPECT_GE(c.bottom - c.top + 1, image.height / 2) << path << ": fills under half";
        // One framing for the whole run: the feet stay on the same rows.
        if (lowest_feet < 0) lowest_feet = c.bottom;
        EXPECT_NEAR(c.bottom, lowest_feet, 2) << path;
    }
}

TEST(RenderCommand, TurntableOfAWalkingZUpCharacterStaysInFrame) {
    FigureOptions o;
    o.motion = FigureOptions::Motion::walk;
    o.z_up = true;
    o.keyframes = 5;
    std::string in = write_poses("render_walk_zup", make_figure_poses(o));
    std::string out = test::scratch_dir("render_walk_zup_out");
    auto j = render_ok({in, "-o", out + "/t_%02d.png", "--up", "z", "--turntable", "12",
                        "--animate", "--width", "120", "--height", "120", "--background",
                        "transparent", "--elevation", "25"});
    ASSERT_EQ(j["outputs"].size(), 12u);
    for (const auto& path : j["outputs"]) {
        Coverage c = coverage(read_image(path.get<std::string>()));
        EXPECT_FALSE(c.touches_border) << path;
        EXPECT_GE(c.bottom - c.top + 1, 60) << path;
    }
}

TEST(RenderCommand, SameCommandTwiceGivesIdenticalBytes) {
    std::string a = test::scratch_dir("render_det_a"), b = test::scratch_dir("render_det_b");
    auto ja = render_ok({wave_dir(), "-o", a + "/f_%02d.png", "--frames", "10:16", "--width", "200",
                         "--height", "150"});
    // Other thread counts must not change a byte either.
    auto jb = render_ok({wave_dir(), "-o", b + "/f_%02d.png", "--frames", "10:16", "--width", "200",
                         "--height", "150", "--threads", "1", "--encode-threads", "1"});
    ASSERT_EQ(ja["outputs"].size(), 6u);
    ASSERT_EQ(jb["outputs"].size(), 6u);
    for (int f = 10; f < 16; ++f) {
        std::string name = "/f_" + std::to_string(f) + ".png";
        EXPECT_EQ(test::read_file(a + name), test::read_file(b + name)) << name;
    }
}

TEST(RenderCommand, FarmSplitsRenderTheFramesOfOneWholeRun) {
    std::string whole = test::scratch_dir("render_split_whole");
    std::string part = test::scratch_dir("render_split_part");
    const std::vector<std::string> size = {"--width", "96", "--height", "72"};
    auto args = [&](const std::string& dir, std::vector<std::string> more) {
        std::vector<std::string> a = {wave_dir(), "-o", dir + "/f_%02d.png"};
        a.insert(a.end(), size.begin(), size.end());
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    render_ok(args(whole, {}));
    // Frames 0..3 hold the arm down: framed on them alone, the camera would come closer.
    render_ok(args(part, {"--frames", "0:3"}));
    for (int f = 0; f < 3; ++f) {
        std::string name = "/f_0" + std::to_string(f) + ".png";
        EXPECT_EQ(test::read_file(whole + name), test::read_file(part + name)) << name;
    }
}

// A point cloud has nothing to draw: exit 2 naming it, nothing written, as glTF output
// refuses it (docs/input.md), for frames, a contact sheet and a dry run alike.
TEST(RenderCommand, APointCloudIsExitTwoWithNothingWritten) {
    std::string in = test::scratch_dir("render_points"),
                out = test::scratch_dir("render_points_out");
    for (int k = 0; k < 3; ++k) {
        Mesh points;
        points.positions = {0, 0, 0, 1, float(k), 0, 0, 1, 1};
        test::write_test_ply(in + "/p" + std::to_string(k) + ".ply", points);
    }
    for (std::vector<std::string> o : {std::vector<std::string>{"-o", out + "/f_%02d.png"},
                                       {"--contact-sheet", out + "/sheet.png"},
                                       {"-o", out + "/f.png", "--pose", "0", "--dry-run"}}) {
        std::vector<std::string> args = {"render", in};
        args.insert(args.end(), o.begin(), o.end());
        auto r = run_keybake(args);
        EXPECT_EQ(r.code, 2) << o[1] << ": " << r.err;
        EXPECT_EQ(r.err, "Error: " + in +
                             "/p0.ply: keybake render draws faces; the poses are a "
                             "point cloud (no faces)\n");
        EXPECT_TRUE(fs::is_empty(out)) << o[1];
    }
}

TEST(RenderCommand, SkipExistingRendersOnlyTheMissingFramesAndDryRunWritesNothing) {
    std::string dir = test::scratch_dir("render_skip");
    const std::vector<std::string> args = {wave_dir(), "-o", dir + "/f_%02d.png", "--width", "96",
                                           "--height", "72", "--frames",          "0:6"};
    render_ok(args);
    const std::string redone = test::read_file(dir + "/f_04.png");
    test::write_file(dir + "/f_02.png", "kept as it is");  // skipped: never read or rewritten
    fs::remove(dir + "/f_04.png");
    std::vector<std::string> again = {"render"};
    again.insert(again.end(), args.begin(), args.end());
    again.insert(again.end(), {"--skip-existing", "--json"});
    auto r = run_keybake(again);
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["kept_existing"], 5);
    EXPECT_EQ(j["outputs"], nlohmann::json::array({dir + "/f_04.png"}));
    EXPECT_EQ(test::read_file(dir + "/f_02.png"), "kept as it is");
    EXPECT_EQ(test::read_file(dir + "/f_04.png"), redone);  // the frame one whole run renders

    std::string dry = test::scratch_dir("render_dry");
    r = run_keybake({"render", wave_dir(), "-o", dry + "/t_%02d.png", "--turntable", "12",
                     "--frames", "4:", "--contact-sheet", dry + "/sheet.png", "--dry-run",
                     "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["render"], "turntable");
    EXPECT_EQ(j["frames"], 8);
    EXPECT_EQ(j["keyframes"].size(), 11u);
    EXPECT_EQ(j["outputs"].size(), 9u);
    EXPECT_EQ(j["outputs"][0], dry + "/t_04.png");
    EXPECT_EQ(j["outputs"][8], dry + "/sheet.png");
    EXPECT_TRUE(fs::is_empty(dry));

    r = run_keybake({"render", wave_dir(), "-o", dry + "/a.gif", "--skip-existing"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err,
              "Error: --skip-existing is for one image per frame (-o "
              "frames/frame_%04d.png), not " +
                  dry + "/a.gif\n");
}

TEST(RenderCommand, TurntableComesBackToItsStartAndIsMirroredHalfWay) {
    std::string out = test::scratch_dir("render_turntable");
    const std::vector<std::string> common = {"--turntable", "8",   "--width",      "160",
                                             "--height",    "120", "--background", "transparent"};
    auto args = [&](const std::string& pattern, std::vector<std::string> more) {
        std::vector<std::string> a = {slab_dir(), "-o", out + pattern};
        a.insert(a.end(), common.begin(), common.end());
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    render_ok(args("/t_%d.png", {}));
    // Frame N of the orbit is frame 0 seen from 360 degrees further round.
    render_ok(args("/n_%d.png", {"--azimuth", "360", "--frames", "0:1"}));
    Image first = read_image(out + "/t_0.png"), again = read_image(out + "/n_0.png");
    auto same = test::compare_images(first, again);
    if (!test::within_tolerance(same))
        test::save_artifacts("turntable_frame_n", again, &first, &same);
    EXPECT_TRUE(test::within_tolerance(same))
        << "mean " << same.mean << " over " << same.over_fraction;

    // Half way round, the front/back symmetric slab's silhouette is the mirror image.
    Image half = read_image(out + "/t_4.png"), mirror = test::mirrored(first);
    size_t differ = 0, covered = 0;
    for (int y = 0; y < half.height; ++y)
        for (int x = 0; x < half.width; ++x) {
            bool a = half.at(x, y)[3] > 127, b = mirror.at(x, y)[3] > 127;
            covered += a;
            differ += a != b;
        }
    EXPECT_GT(covered, 1000u);
    if (differ > covered / 100) test::save_artifacts("turntable_half", half, &mirror, nullptr);
    EXPECT_LE(differ, covered / 100) << differ << " of " << covered << " pixels";
    // ... and a quarter of the way round it is not (the slab is seen edge on).
    Coverage quarter = coverage(read_image(out + "/t_2.png")), front = coverage(first);
    EXPECT_LT(quarter.right - quarter.left, (front.right - front.left) / 2);
}

TEST(RenderCommand, TransparentBackgroundWritesRealAlpha) {
    std::string out = test::scratch_dir("render_alpha");
    render_ok({wave_dir(), "-o", out + "/a.png", "--pose", "4", "--width", "160", "--height", "120",
               "--background", "transparent"});
    render_ok({wave_dir(), "-o", out + "/o.png", "--pose", "4", "--width", "160", "--height", "120",
               "--background", "#204080"});
    Image a = read_image(out + "/a.png"), o = read_image(out + "/o.png");
    ASSERT_EQ(a.channels, 4);
    ASSERT_EQ(o.channels, 3);  // opaque renders are written as RGB
    size_t clear = 0, solid = 0, partial = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            uint8_t alpha = a.at(x, y)[3];
            (alpha == 0 ? clear : alpha == 255 ? solid : partial)++;
            if (alpha == 0) {
                // where the transparent render is clear, the opaque one shows the background
                const uint8_t* p = o.at(x, y);
                EXPECT_EQ(p[0], 0x20);
                EXPECT_EQ(p[1], 0x40);
                EXPECT_EQ(p[2], 0x80);
            }
        }
    EXPECT_GT(clear, a.pixels.size() / 8);
    EXPECT_GT(solid, 500u);
    EXPECT_GT(partial, 50u);  // anti-aliased edges
    EXPECT_EQ(a.at(0, 0)[3], 0);
}

// Mean colour saturation (max - min channel) over the character's pixels.
double saturation(const Image& image) {
    double sum = 0;
    size_t n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = image.at(x, y);
            if (p[3] != 255) continue;
            sum += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
            ++n;
        }
    return n ? sum / double(n) : 0;
}

TEST(RenderCommand, VertexColoursWhenPresentClayOtherwise) {
    std::string out = test::scratch_dir("render_clay_out");
    render_ok({wave_dir(), "-o", out + "/colour.png", "--pose", "0", "--width", "160", "--height",
               "120", "--background", "transparent"});
    render_ok({clay_dir(), "-o", out + "/clay.png", "--pose", "0", "--width", "160", "--height",
               "120", "--background", "transparent"});
    Image colour = read_image(out + "/colour.png"), clay = read_image(out + "/clay.png");
    EXPECT_GT(saturation(colour), 60);  // red shirt, blue trousers, skin
    EXPECT_LT(saturation(clay), 30);    // one neutral material
    // The red shirt: somewhere in the middle of the coloured figure red dominates.
    bool red = false;
    for (int y = 30; y < 70; ++y)
        for (int x = 60; x < 100; ++x) {
            const uint8_t* p = colour.at(x, y);
            red = red || (p[3] == 255 && p[0] > 2 * p[1] && p[0] > 2 * p[2]);
        }
    EXPECT_TRUE(red);
}

// A textured quad facing the camera shows its texture's four colours in the right corners
// (red top left, green top right, blue bottom left, yellow bottom right: the image as
// stored, v up in the UVs); --no-texture draws it plain.
TEST(RenderCommand, TexturedQuadShowsItsTextureInTheRightCorners) {
    std::string d = test::write_textured_quad_poses(test::scratch_dir("render_textured"));
    std::string out = test::scratch_dir("render_textured_out");
    render_ok({d + "/quad_0.ply", "-o", out + "/t.png", "--width", "200", "--height", "200",
               "--elevation", "0", "--samples", "1", "--background", "transparent"});
    render_ok({d + "/quad_0.ply", "-o", out + "/plain.png", "--width", "200", "--height", "200",
               "--elevation", "0", "--samples", "1", "--background", "transparent",
               "--no-texture"});
    Image t = read_image(out + "/t.png"), plain = read_image(out + "/plain.png");
    // The quad's extent in the image: the opaque pixels.
    int x0 = t.width, x1 = -1, y0 = t.height, y1 = -1;
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x)
            if (t.at(x, y)[3] == 255) {
                x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y),
                y1 = std::max(y1, y);
            }
    ASSERT_GT(x1 - x0, 50);
    // The texel centres (u, v = 1/4, 3/4): each texel's own colour, lit.
    auto dominant = [&](const Image& im, double fx, double fy) {
        const uint8_t* p = im.at(x0 + int(fx * (x1 - x0)), y0 + int(fy * (y1 - y0)));
        int best = p[0] >= p[1] && p[0] >= p[2] ? 0 : p[1] >= p[2] ? 1 : 2;
        bool yellow = p[0] > 2 * p[2] && p[1] > 2 * p[2];
        return yellow ? 3 : best;
    };
    EXPECT_EQ(dominant(t, 0.25, 0.25), 0);  // red, top left
    EXPECT_EQ(dominant(t, 0.75, 0.25), 1);  // green, top right
    EXPECT_EQ(dominant(t, 0.25, 0.75), 2);  // blue, bottom left
    EXPECT_EQ(dominant(t, 0.75, 0.75), 3);  // yellow, bottom right
    EXPECT_GT(saturation(t), 60);
    EXPECT_LT(saturation(plain), 30);  // clay
}

TEST(RenderCommand, ContactSheetHasOneLabelledCellPerKeyframe) {
    std::string out = test::scratch_dir("render_sheet");
    auto j = render_ok({clay_dir(), "--contact-sheet", out + "/sheet.png", "--sheet-cell", "80x100",
                        "--background", "transparent"});
    ASSERT_EQ(j["outputs"].size(), 1u);
    Image sheet = read_image(out + "/sheet.png");
    ContactSheetSettings s;
    s.cell_width = 80;
    s.cell_height = 100;
    ContactSheetLayout layout = contact_sheet_layout(5, s);
    ASSERT_EQ(layout.columns, 3);
    ASSERT_EQ(layout.rows, 2);
    ASSERT_EQ(sheet.width, layout.width);
    ASSERT_EQ(sheet.height, layout.height);
    for (int k = 0; k < 6; ++k) {
        int x0 = layout.cell_x(k, 80), y0 = layout.cell_y(k, 100);
        size_t figure = 0, label = 0;
        for (int y = 0; y < 100; ++y)
            for (int x = 0; x < 80; ++x) figure += sheet.at(x0 + x, y0 + y)[3] != 0;
        for (int y = 100; y < 100 + layout.label_height; ++y)
            for (int x = 0; x < 80; ++x) label += sheet.at(x0 + x, y0 + y)[3] != 0;
        if (k < 5) {
            EXPECT_GT(figure, 300u) << "cell " << k;
            EXPECT_GT(label, 20u) << "label " << k;
        } else {
            EXPECT_EQ(figure + label, 0u) << "the grid's spare cell is empty";
        }
    }
}

TEST(RenderCommand, GifHoldsEveryFrameAndLoops) {
    std::string out = test::scratch_dir("render_gif");
    auto j = render_ok(
        {clay_dir(), "-o", out + "/anim.gif", "--width", "64", "--height", "48", "--fps", "10"});
    ASSERT_EQ(j["outputs"].size(), 1u);
    std::string bytes = test::read_file(out + "/anim.gif");
    EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
    EXPECT_NE(bytes.find("NETSCAPE2.0"), std::string::npos);  // the looping extension
    int frames = int(j["frames"]);
    EXPECT_EQ(frames, 9);  // 5 keyframes over 0.8 s at 10 fps
    size_t images = 0;
    for (size_t i = 0; (i = bytes.find("\x21\xf9\x04", i)) != std::string::npos; ++i) ++images;
    EXPECT_EQ(images, size_t(frames));
}

TEST(RenderCommand, NoUsableContextIsExitThree) {
    // Mesa then offers only an OpenGL 2.1 compatibility context.
    setenv("MESA_GL_VERSION_OVERRIDE", "2.1", 1);
    std::string out = test::scratch_dir("render_noctx");
    auto r = run_keybake({"render", clay_dir(), "-o", out + "/f_%d.png"});
    unsetenv("MESA_GL_VERSION_OVERRIDE");
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("OpenGL 3.3"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(out));
}

TEST(RenderCommand, BadUsageIsExitTwo) {
    std::string out = test::scratch_dir("render_usage");
    const std::vector<std::vector<std::string>> cases = {
        {"-o", out + "/one.png"},  // 9 frames into one file
        {"-o", out + "/f_%d.jpg"},
        {"-o", out + "/f_%d.png", "--background", "red"},
        {"-o", out + "/f_%d.png", "--animate"},
        {"-o", out + "/f_%d.png", "--pose", "5"},
        {"-o", out + "/f_%d.png", "--pose", "1", "--time", "0.1"},
        {"-o", out + "/f_%d.png", "--frames", "99:"},
        {"-o", out + "/f_%d.png", "--png-compression", "10"},
        {},
    };
    for (const auto& c : cases) {
        std::vector<std::string> args = {"render", clay_dir()};
        args.insert(args.end(), c.begin(), c.end());
        auto r = run_keybake(args);
        EXPECT_EQ(r.code, 2) << testing::PrintToString(c) << r.err;
        EXPECT_NE(r.err.find("Error: "), std::string::npos);
    }
    EXPECT_TRUE(fs::is_empty(out));
}

TEST(RenderCommand, FramesKeepTheirGlobalNumbers) {
    std::string out = test::scratch_dir("render_numbers");
    auto j = render_ok({clay_dir(), "-o", out + "/f_%04d.png", "--frames", "3:5", "--width", "32",
                        "--height", "32"});
    EXPECT_EQ(j["outputs"], nlohmann::json({out + "/f_0003.png", out + "/f_0004.png"}));
    EXPECT_EQ(j["first_frame"], 3);
}

TEST(RenderCommand, ACameraInsideTheCharacterSeesItsInsideWalls) {
    // --camera-distance 0.05 puts the camera inside the torso: back faces are all it can see,
    // so the closed parts must not be culled there (they are when framed from outside).
    std::string out = test::scratch_dir("render_inside");
    render_ok({wave_dir(), "-o", out + "/in.png", "--pose", "0", "--camera-distance", "0.05",
               "--elevation", "0", "--width", "64", "--height", "48", "--background",
               "transparent"});
    Image image = read_image(out + "/in.png");
    size_t covered = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) covered += image.at(x, y)[3] == 255;
    EXPECT_GT(covered, size_t(image.width * image.height) * 9 / 10);
}

// A turntable that plays the animation three times holds the keyframe window, not every
// keyframe: each pass reads the keyframes again, the framing pass's and the frames'.
TEST(RenderCommand, ALoopingTurntableHoldsTheKeyframeWindow) {
    const std::string out = test::scratch_dir("render_loop");
    // 11 keyframes, 2 s: 21 frames a pass at 10 fps.
    nlohmann::json j = render_ok({wave_dir(), "-o", out + "/t_%04d.png", "--turntable", "63",
                                  "--animate", "--fps", "10", "--width", "32", "--height", "32"});
    ASSERT_TRUE(j.contains("keyframe_window")) << j.dump();
    const nlohmann::json& w = j["keyframe_window"];
    EXPECT_TRUE(w["streamed"].get<bool>());
    EXPECT_EQ(w["support"].get<int>(), 3);
    EXPECT_LE(w["held_peak"].get<int>(), 4) << w.dump();
    // Keyframes 1 ... 10 once a pass, three passes, framing and frames.
    EXPECT_EQ(w["read"].get<int>(), 2 * 3 * 10) << w.dump();
    fs::remove_all(out);
}

TEST(RenderCommand, PeakMemoryDoesNotGrowWithFrameCount) {
    // 31 and 301 frames of a 20k-vertex character at 320x180: frames are encoded and written
    // as they come, so the longer run holds no more than the shorter one.
    static std::string dir = [] {
        FigureOptions o;
        o.keyframes = 3;
        o.target_vertices = 20000;
        return write_poses("render_memory_poses", make_figure_poses(o));
    }();
    auto run = [&](const char* fps) {
        std::string out = test::scratch_dir(std::string("render_memory_") + fps);
        auto r = run_keybake({"render", dir, "-o", out + "/f_%04d.png", "--fps", fps, "--width",
                              "320", "--height", "180", "-q"});
        EXPECT_EQ(r.code, 0) << r.err;
        fs::remove_all(out);
        return r.max_rss_kib;
    };
    long small = run("75"), large = run("750");  // 31 vs 301 frames
    EXPECT_GT(small, 0);
    EXPECT_LT(std::abs(large - small), 16 * 1024) << small << " KiB vs " << large << " KiB";
}

}  // namespace
}  // namespace kb

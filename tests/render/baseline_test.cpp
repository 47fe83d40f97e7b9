// Renders compared with checked-in baselines (tests/render/baselines/*.png, 160x120) within
// the tolerance of image_check.h. On a mismatch or a missing baseline the actual image, the
// expected one and a difference image are saved under <build>/render-test-artifacts/.
// To regenerate after an intended change: KEYBAKE_UPDATE_BASELINES=1 ctest -R Baseline,
// then look at every image before committing it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "samples/figure/figure.h"
#include "tests/render/image_check.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;

const std::string& figure_dir() {
    static std::string dir = [] {
        std::string d = test::scratch_dir("baseline_figure");
        auto poses = make_figure_poses({});
        for (size_t k = 0; k < poses.size(); ++k)
            test::write_test_ply(d + "/pose_" + std::to_string(k + 1) + ".ply", poses[k]);
        return d;
    }();
    return dir;
}

const std::string& clay_figure_dir() {
    static std::string dir = [] {
        std::string d = test::scratch_dir("baseline_clay");
        FigureOptions o;
        o.colors = false;
        auto poses = make_figure_poses(o);
        for (size_t k = 0; k < poses.size(); ++k)
            test::write_test_ply(d + "/pose_" + std::to_string(k + 1) + ".ply", poses[k]);
        return d;
    }();
    return dir;
}

void check_baseline(const std::string& name, const std::string& input,
                    std::vector<std::string> args, const std::string& produced_name = "") {
    std::string out = test::scratch_dir("baseline_" + name);
    std::vector<std::string> all = {"render", input, "--width", "160", "--height", "120", "-q"};
    bool has_output = false;
    for (auto& a : args) {
        has_output = has_output || a == "-o";
        if (a.rfind("OUT/", 0) == 0) a = out + a.substr(3);  // OUT/x: x in the scratch dir
    }
    all.insert(all.end(), args.begin(), args.end());
    if (!has_output) all.insert(all.end(), {"-o", out + "/" + name + ".png"});
    auto r = test::run_keybake(all);
    ASSERT_EQ(r.code, 0) << r.err;
    Image actual = read_image(out + "/" + (produced_name.empty() ? name + ".png" : produced_name));

    std::string baseline =
        std::string(KEYBAKE_SOURCE_DIR) + "/tests/render/baselines/" + name + ".png";
    if (std::getenv("KEYBAKE_UPDATE_BASELINES")) {
        fs::create_directories(fs::path(baseline).parent_path());
        fs::copy_file(out + "/" + (produced_name.empty() ? name + ".png" : produced_name), baseline,
                      fs::copy_options::overwrite_existing);
        return;
    }
    if (!fs::exists(baseline)) {
        std::string dir = test::save_artifacts(name, actual, nullptr, nullptr);
        FAIL() << "no baseline " << baseline << "; the actual image is in " << dir;
    }
    Image expected = read_image(baseline);
    auto d = test::compare_images(actual, expected);
    if (!test::within_tolerance(d)) {
        std::string dir = test::save_artifacts(name, actual, &expected, &d);
        FAIL() << name << " differs from its baseline: mean " << d.mean << ", "
               << 100 * d.over_fraction << "% of pixels off by more than 24, max " << d.max
               << "; actual, expected and diff images are in " << dir;
    }
}

TEST(Baseline, ColouredFigureMidWave) {
    check_baseline("wave_pose4", figure_dir(), {"--pose", "4"});
}

TEST(Baseline, ColouredFigureAtATime) {
    check_baseline("wave_time", figure_dir(), {"--time", "1.1", "--azimuth", "-35"});
}

TEST(Baseline, ClayFlatWireframe) {
    check_baseline("clay_flat_wire", clay_figure_dir(),
                   {"--pose", "6", "--shading", "flat", "--wireframe", "--background", "#d8d8d0"});
}

TEST(Baseline, TurntableQuarter) {
    check_baseline("turntable_quarter", figure_dir(),
                   {"--turntable", "4", "--frames", "1:2", "--pose", "2", "-o", "OUT/t_%d.png"},
                   "t_1.png");
}

TEST(Baseline, TransparentFigure) {
    check_baseline("wave_transparent", figure_dir(),
                   {"--pose", "8", "--background", "transparent", "--elevation", "30"});
}

}  // namespace
}  // namespace kb

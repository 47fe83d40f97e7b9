// The CLI library called directly (cli/options.h, cli/render_options.h), the output-format
// table (io/output_formats.h) and "did you mean" (core/suggest.h): flags in, a validated
// plan or one InputError out. The binary tests keep exit codes and end-to-end behaviour.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "cli/options.h"
#include "core/error.h"
#include "core/suggest.h"
#include "io/output_formats.h"
#include "tests/support/fixtures.h"
#ifdef KEYBAKE_HAS_RENDER
#include "cli/render_options.h"
#endif

namespace kb {
namespace {

template <typename F>
std::string input_error(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

BakeFlags bake_flags(const std::string& output) {
    BakeFlags f;
    f.inputs = {"poses"};
    f.output = output;
    return f;
}

TEST(Suggest, ClosestNameByEditsThenPrefix) {
    const std::vector<std::string> schemes = scheme_names();
    EXPECT_EQ(closest_name("bezir", schemes), "bezier");
    EXPECT_EQ(closest_name("bezeir2", schemes), "bezier2");      // two neighbours swapped
    EXPECT_EQ(closest_name("Linear", schemes), "linear");        // case aside, the same name
    EXPECT_EQ(closest_name("catmull", schemes), "catmull-rom");  // the only one it starts
    EXPECT_EQ(closest_name("bez", schemes), "");                 // starts three: ambiguous
    EXPECT_EQ(closest_name("spline", schemes), "bspline");
    EXPECT_EQ(closest_name("cubic", schemes), "");
    EXPECT_EQ(closest_name("", schemes), "");
    EXPECT_EQ(did_you_mean("kuda", {"auto", "cpu", "cuda"}), " (did you mean \"cuda\"?)");
    EXPECT_EQ(did_you_mean("gpu", {"auto", "cpu", "cuda"}), " (did you mean \"cpu\"?)");
    EXPECT_EQ(did_you_mean("metal", {"auto", "cpu", "cuda"}), "");
}

TEST(OutputFormats, TableIsConsistent) {
    std::set<std::string> names, extensions;
    for (const OutputFormat& f : output_formats()) {
        EXPECT_TRUE(names.insert(f.name).second) << f.name;
        EXPECT_TRUE(extensions.insert(f.extension).second) << f.extension;
        EXPECT_EQ(std::string(".") + f.name, f.extension);
        EXPECT_EQ(find_output_format(f.example, f.command), &f) << f.example;
        EXPECT_EQ(f.make_sink != nullptr, f.command == OutputCommand::bake) << f.name;
        // The example of a per-frame type has a frame field; a whole-animation one has none.
        EXPECT_EQ(parse_frame_pattern(f.example).has_value(), f.files != OutputFiles::one)
            << f.example;
        EXPECT_GT(std::string(f.description).size(), 10u);
    }
    EXPECT_EQ(find_output_format("OUT/ANIM.GLB", OutputCommand::bake)->name, std::string("glb"));
    EXPECT_EQ(find_output_format("anim.glb", OutputCommand::render), nullptr);
    EXPECT_EQ(find_output_format("anim.gif", OutputCommand::bake), nullptr);
    EXPECT_EQ(find_output_format("anim", OutputCommand::bake), nullptr);
}

TEST(OutputFormats, MessagesListTheTable) {
    std::string m = unknown_output_message("out/anim.glbb", OutputCommand::bake);
    EXPECT_EQ(m.rfind("out/anim.glbb: unknown output type (did you mean \".glb\"?) (use ", 0), 0u)
        << m;
    for (const OutputFormat& f : output_formats())
        EXPECT_EQ(m.find(f.example) != std::string::npos, f.command == OutputCommand::bake) << m;
    EXPECT_EQ(unknown_output_message("x.jpg", OutputCommand::render),
              "x.jpg: unknown render output type (use frames/frame_%04d.png, still.png, anim.gif, "
              "turntable.mp4, anim.mov or anim.webm)");
    EXPECT_EQ(
        output_examples(OutputCommand::render, " | ", " | "),
        "frames/frame_%04d.png | still.png | anim.gif | turntable.mp4 | anim.mov | anim.webm");
}

TEST(OutputFormats, DocsListEveryType) {
    // docs/usage.md (bake) and docs/render.md (render) have a row for every type.
    for (const char* doc : {"docs/usage.md", "docs/render.md"}) {
        std::ifstream in(std::string(KEYBAKE_SOURCE_DIR) + "/" + doc);
        std::stringstream text;
        text << in.rdbuf();
        OutputCommand command =
            std::string(doc) == "docs/usage.md" ? OutputCommand::bake : OutputCommand::render;
        std::vector<std::string> rows;  // the lines of its tables
        for (std::string line; std::getline(text, line);)
            if (line.rfind("| `", 0) == 0) rows.push_back(line);
        for (const OutputFormat& f : output_formats()) {
            if (f.command != command) continue;
            bool listed = false;
            for (const std::string& row : rows)
                listed =
                    listed || row.find(std::string("`") + f.example + "`") != std::string::npos;
            EXPECT_TRUE(listed) << doc << " has no table row for " << f.example;
        }
    }
}

TEST(PlanBake, EveryOutputTypeOfTheTable) {
    for (const OutputFormat& f : output_formats()) {
        if (f.command != OutputCommand::bake) continue;
        BakePlan plan = plan_bake(bake_flags(std::string("out/") + f.example));
        EXPECT_EQ(plan.format, &f);
        EXPECT_EQ(plan.sink.pattern.has_value(), f.files == OutputFiles::either) << f.name;
        // The table's `blended` (what --dry-run shows a window for) is what the writer asks
        // of the bake loop.
        plan.sink.path = test::scratch_dir("plan_bake") + "/" + f.example;
        plan.sink.pattern = output_pattern(f, plan.sink.path);
        EXPECT_EQ(make_output_sink(plan.sink)->needs_positions(), f.blended) << f.name;
    }
}

TEST(PlanBake, GltfOptionsFromFlags) {
    BakeFlags f = bake_flags("a.glb");
    f.gltf_curve = "exact";
    f.sparse = "off";
    f.up = "z";
    f.compress = true;
    f.scheme = "catmull-rom";
    BakePlan plan = plan_bake(f);
    EXPECT_EQ(plan.scheme, Scheme::catmull_rom);
    EXPECT_EQ(plan.sink.gltf.curve, GltfOptions::Curve::exact);
    EXPECT_EQ(plan.sink.gltf.sparse, GltfOptions::Sparse::off);
    EXPECT_TRUE(plan.sink.gltf.z_up);
    EXPECT_TRUE(plan.sink.gltf.compress);
}

TEST(PlanBake, BadValuesNameTheFlagAndTheChoices) {
    auto with = [](void (*set)(BakeFlags&)) {
        BakeFlags f = bake_flags("a.glb");
        set(f);
        return input_error([&] { plan_bake(f); });
    };
    EXPECT_EQ(with([](BakeFlags& f) { f.scheme = "bezir"; }),
              "--scheme bezir: unknown scheme (did you mean \"bezier\"?) (one of: bezier2 "
              "bezier2-through bezier linear catmull-rom bspline)");
    EXPECT_EQ(with([](BakeFlags& f) { f.device = "kuda"; }),
              "--device kuda: expected auto, cpu or cuda (did you mean \"cuda\"?)");
    EXPECT_EQ(with([](BakeFlags& f) { f.gltf_curve = "exakt"; }),
              "--gltf-curve exakt: expected sampled or exact (did you mean \"exact\"?)");
    EXPECT_EQ(with([](BakeFlags& f) { f.sparse = "yes"; }),
              "--sparse yes: expected auto, on or off");
    EXPECT_EQ(with([](BakeFlags& f) { f.up = "Z"; }),
              "--up Z: expected y or z (did you mean \"z\"?)");
    EXPECT_EQ(with([](BakeFlags& f) {
                  f.output = "f_%04d.pyl";
              }).rfind("f_%04d.pyl: unknown output type (did you mean \".ply\"?)", 0),
              0u);
    EXPECT_EQ(with([](BakeFlags& f) {
                  f.output = "a.glb";
                  f.time = 0.5;
                  f.given = {"--time"};
              }),
              "--time bakes the pose at one time to one mesh file (-o still.ply), not to a.glb");
    EXPECT_EQ(with([](BakeFlags& f) {
                  f.output = "f_%04d.obj";
                  f.time = 0.5;
                  f.given = {"--time"};
              }),
              "--time bakes the pose at one time to one mesh file (-o still.obj), not to "
              "f_%04d.obj");
    EXPECT_EQ(with([](BakeFlags& f) {
                  f.output = "still.ply";
                  f.time = 0.5;
                  f.timing.frames = "3";
                  f.given = {"--time", "--frames"};
              }).rfind("--time and --frames: give one of them", 0),
              0u);
    EXPECT_EQ(with([](BakeFlags& f) {
                  f.output = "still.ply";
                  f.time = NAN;
                  f.given = {"--time"};
              }).rfind("--time nan: ", 0),
              0u);
    EXPECT_NE(with([](BakeFlags& f) { f.output = "f_%d_%d.obj"; }).find("f_%d_%d.obj"),
              std::string::npos);
}

TEST(PlanBake, OneMeshFileTakesOneFrame) {
    BakePlan plan = plan_bake(bake_flags("frames/still.ply"));
    EXPECT_FALSE(plan.sink.pattern);
    const std::string hint = "or --frames F, or --time T, for one frame";
    check_one_frame_per_file(*plan.format, "frames/still.ply", plan.sink.pattern, 1, hint);
    EXPECT_EQ(input_error([&] {
                  check_one_frame_per_file(*plan.format, "frames/still.ply", plan.sink.pattern, 41,
                                           hint);
              }),
              "frames/still.ply: 41 frames need a frame number field, e.g. frame_%04d.ply (or "
              "--frames F, or --time T, for one frame)");
    BakePlan glb = plan_bake(bake_flags("a.glb"));  // one file for the whole run
    check_one_frame_per_file(*glb.format, "a.glb", glb.sink.pattern, 41, hint);
    Timeline timeline = make_timeline(3, 0, {}, 30);  // keys at 0, 0.2, 0.4 s
    check_key_time("--time", 0.4, timeline);
    EXPECT_EQ(input_error([&] { check_key_time("--time", 0.5, timeline); }),
              "--time 0.5: outside the keyframe times 0 to 0.4 s");
}

TEST(PlanBake, ThreadsOnlyWhenGivenAndInRange) {
    BakeFlags f = bake_flags("a.glb");
    f.threads = 0;
    EXPECT_NO_THROW(plan_bake(f));  // not given: every core
    f.given = {"--threads"};
    EXPECT_EQ(input_error([&] { plan_bake(f); }),
              "--threads 0: expected a whole number from 1 to 1024");
    f.threads = -1;
    EXPECT_EQ(input_error([&] { plan_bake(f); }),
              "--threads -1: expected a whole number from 1 to 1024");
    f.threads = 10000;
    EXPECT_EQ(input_error([&] { plan_bake(f); }),
              "--threads 10000: expected a whole number from 1 to 1024");
    f.threads = 3;
    EXPECT_NO_THROW(plan_bake(f));
}

TEST(CheckNumber, RangesAndNonFiniteValues) {
    EXPECT_NO_THROW(check_number("--elevation", 89.5, -90, 90, true));
    EXPECT_EQ(input_error([] { check_number("--elevation", 90, -90, 90, true); }),
              "--elevation 90: expected a number above -90 and below 90");
    EXPECT_EQ(input_error([] { check_number("--duration", -2, 0, INFINITY, true); }),
              "--duration -2: expected a number above 0");
    EXPECT_EQ(input_error([] { check_number("--time", NAN, -INFINITY, INFINITY); }),
              "--time nan: expected a finite number");
    EXPECT_EQ(input_error([] { check_number("--fov", 0.5, 1, 170); }),
              "--fov 0.5: expected a number from 1 to 170");
}

TEST(CheckOneOf, AcceptsOnlyTheNames) {
    EXPECT_NO_THROW(check_one_of("--shading", "flat", {"smooth", "flat"}));
    EXPECT_EQ(input_error([] {
                  check_one_of("--shading", "", {"smooth", "flat"});
              }),
              "--shading : expected smooth or flat");
}

TEST(Timing, DurationMustBePositiveAndNotWithTimes) {
    TimingSettings t;
    t.duration = 0;
    EXPECT_NO_THROW(timeline_for(t, 3));  // not given: the default pace
    t.duration_given = true;
    EXPECT_EQ(input_error([&] { timeline_for(t, 3); }), "--duration 0: expected a number above 0");
    t.duration = -2;
    EXPECT_EQ(input_error([&] { timeline_for(t, 3); }), "--duration -2: expected a number above 0");
    t.duration = 1;
    EXPECT_EQ(timeline_for(t, 3).key_times.back(), 1.0);
    t.times = "0,0.5,2";
    EXPECT_EQ(input_error([&] { timeline_for(t, 3); }),
              "--duration and --times: give one of them (the keyframe times fix the duration)");
}

TEST(Timing, MessagesNameTheFlags) {
    TimingSettings t;
    t.fps = 0;
    EXPECT_EQ(input_error([&] { timeline_for(t, 3); }).rfind("--fps must be", 0), 0u);
    t.fps = 30;
    t.times = "0,1";
    EXPECT_EQ(input_error([&] { timeline_for(t, 3); }), "--times has 2 values for 3 keyframes");
    t.times.clear();
    t.frames = "9:3";
    EXPECT_EQ(input_error([&] { frame_range_for(t, 20); }).rfind("--frames 9:3", 0), 0u);
}

#ifdef KEYBAKE_HAS_RENDER
RenderFlags render_flags(const std::string& output) {
    RenderFlags f;
    f.inputs = {"poses"};
    f.output = output;
    return f;
}

TEST(PlanRender, OutputsFromTheTable) {
    RenderJob seq = plan_render(render_flags("out/f_%04d.png"));
    EXPECT_EQ(seq.format, "png");
    ASSERT_TRUE(seq.pattern.has_value());
    EXPECT_EQ(seq.pattern->format(7), "out/f_0007.png");
    RenderJob still = plan_render(render_flags("still.PNG"));
    EXPECT_EQ(still.format, "png");
    EXPECT_FALSE(still.pattern.has_value());
    EXPECT_EQ(plan_render(render_flags("a.gif")).format, "gif");
    RenderFlags sheet_only = render_flags("");
    sheet_only.contact_sheet = "sheet.png";
    EXPECT_EQ(plan_render(sheet_only).format, "");
}

TEST(PlanRender, ChecksBeforeAnyPoseIsRead) {
    auto with = [](void (*set)(RenderFlags&)) {
        RenderFlags f = render_flags("f_%d.png");
        set(f);
        return input_error([&] { plan_render(f); });
    };
    EXPECT_EQ(with([](RenderFlags& f) { f.output.clear(); }),
              "nothing to render: give -o OUT (frames/frame_%04d.png, still.png, anim.gif, "
              "turntable.mp4, anim.mov or anim.webm) "
              "and/or --contact-sheet sheet.png");
    EXPECT_EQ(with([](RenderFlags& f) { f.output = "a.jpg"; }),
              "a.jpg: unknown render output type (use frames/frame_%04d.png, still.png, anim.gif, "
              "turntable.mp4, anim.mov or anim.webm)");
    EXPECT_EQ(with([](RenderFlags& f) { f.shading = "flt"; }),
              "--shading flt: expected smooth or flat (did you mean \"flat\"?)");
    EXPECT_EQ(with([](RenderFlags& f) { f.png_filter = "peath"; }),
              "--png-filter peath: expected none, sub, up, avg, paeth or adaptive (did you mean "
              "\"paeth\"?)");
    EXPECT_EQ(with([](RenderFlags& f) { f.width = 0; }),
              "--width 0: expected a whole number from 1 to 16384");
    EXPECT_EQ(with([](RenderFlags& f) { f.height = 100000; }),
              "--height 100000: expected a whole number from 1 to 16384");
    EXPECT_EQ(with([](RenderFlags& f) { f.samples = 65; }),
              "--samples 65: expected a whole number from 1 to 64");
    EXPECT_EQ(with([](RenderFlags& f) { f.fov = 170; }),
              "--fov 170: expected a number above 1 and below 170");
    EXPECT_EQ(with([](RenderFlags& f) { f.png_compression = 10; }),
              "--png-compression 10: expected a whole number from 0 to 9");
    EXPECT_EQ(with([](RenderFlags& f) { f.background = "#12345"; }),
              "--background #12345: expected #RRGGBB or transparent");
    EXPECT_EQ(with([](RenderFlags& f) { f.animate = true; }).rfind("--animate goes with", 0), 0u);
    EXPECT_EQ(with([](RenderFlags& f) {
                  f.pose = 1;
                  f.time = 0.5;
              }),
              "--time and --pose: give one of them");
    EXPECT_EQ(with([](RenderFlags& f) { f.sheet_cell = "8x8"; }).rfind("--sheet-cell 8x8", 0), 0u);
}

TEST(PlanRender, ValuesThatMeanSomethingOnlyWhenGiven) {
    auto given = [](const char* flag, void (*set)(RenderFlags&)) {
        RenderFlags f = render_flags("f_%d.png");
        set(f);
        f.given = {flag};
        return input_error([&] { plan_render(f); });
    };
    EXPECT_EQ(given("--pose", [](RenderFlags& f) { f.pose = -1; }),
              "--pose -1: a keyframe index, 0 for the first pose");
    EXPECT_EQ(given("--turntable", [](RenderFlags& f) { f.turntable = 0; }),
              "--turntable 0: a frame count, 1 or more (the frames of one orbit)");
    EXPECT_EQ(given("--threads", [](RenderFlags& f) { f.threads = 0; }),
              "--threads 0: expected a whole number from 1 to 1024");
    EXPECT_EQ(given("--encode-threads", [](RenderFlags& f) { f.encode_threads = 5000; }),
              "--encode-threads 5000: expected a whole number from 1 to 1024");
    EXPECT_EQ(given("--sheet-columns", [](RenderFlags& f) { f.sheet_columns = 0; }),
              "--sheet-columns 0: expected a whole number from 1 to 1024");
    EXPECT_EQ(given("--camera-distance", [](RenderFlags& f) { f.camera_distance = 0; }),
              "--camera-distance 0: expected a number above 0");
    EXPECT_EQ(given("--time", [](RenderFlags& f) { f.time = INFINITY; }),
              "--time inf: expected a finite number");
    EXPECT_EQ(given("--elevation", [](RenderFlags& f) { f.elevation = -90; }),
              "--elevation -90: expected a number above -90 and below 90");
    RenderFlags defaults = render_flags("f_%d.png");  // none given: the defaults are fine
    EXPECT_NO_THROW(plan_render(defaults));
}

TEST(PlanRender, FitToPosesChecksPoseTimeAndStill) {
    PoseSet poses;
    for (int k = 0; k < 3; ++k) {
        poses.names.push_back("p" + std::to_string(k) + ".ply");
        poses.positions.push_back({0, 0, 0, 1, 0, 0, 0, 1, 0});
    }
    poses.face_offsets = {0, 3};
    poses.face_indices = {0, 1, 2};
    Timeline timeline = make_timeline(3, 0, {}, 30);  // 0 .. 0.4 s, 13 frames

    RenderFlags f = render_flags("still.png");
    f.pose = 3;
    RenderJob job = plan_render(f);
    EXPECT_EQ(input_error([&] { fit_render_to_poses(job, f, poses, timeline); }),
              "--pose 3: keyframes are numbered 0 to 2");
    f.pose = 2;
    job = plan_render(f);
    fit_render_to_poses(job, f, poses, timeline);
    EXPECT_EQ(job.range.count(), 1);
    EXPECT_EQ(job.sheet_labels, (std::vector<std::string>{"p0 t=0.00", "p1 t=0.20", "p2 t=0.40"}));

    RenderFlags seq = render_flags("still.png");  // 13 frames into one image
    job = plan_render(seq);
    EXPECT_EQ(input_error([&] { fit_render_to_poses(job, seq, poses, timeline); }),
              "still.png: 13 frames need a frame number field, e.g. frame_%04d.png (or anim.gif, "
              "turntable.mp4)");
    seq.timing.frames = "12";
    job = plan_render(seq);
    fit_render_to_poses(job, seq, poses, timeline);
    EXPECT_EQ(job.range.first, 12);

    RenderFlags late = render_flags("t.png");
    late.time = 0.5;
    job = plan_render(late);
    EXPECT_EQ(input_error([&] {
                  fit_render_to_poses(job, late, poses, timeline);
              }).rfind("--time 0.5: outside the keyframe times", 0),
              0u);
}
#endif

}  // namespace
}  // namespace kb

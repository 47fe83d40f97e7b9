// The keyframe window from the command line (docs/schemes.md#the-keyframe-window): a slice
// reads only the keyframes its frames use and equals the same frames of a whole run, memory
// does not grow with the keyframe count, and a pose that differs anywhere in a long sequence
// is still exit 2 naming it, with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "core/schemes.h"
#include "io/mesh_reader.h"
#include "samples/figure/blender_ply.h"
#include "samples/figure/figure.h"
#include "tests/support/fixtures.h"

namespace kb::test {
namespace {

namespace fs = std::filesystem;

// `keyframes` walk poses of the procedural figure as Blender's PLY exporter writes them.
std::string figure_dir(const std::string& name, int keyframes, size_t vertices) {
    std::string dir = scratch_dir(name);
    FigureOptions o;
    o.keyframes = keyframes;
    o.target_vertices = vertices;
    o.motion = FigureOptions::Motion::walk;
    std::vector<Mesh> poses = make_figure_poses(o);
    char file[32];
    for (size_t k = 0; k < poses.size(); ++k) {
        std::snprintf(file, sizeof file, "/walk_%03zu.ply", k);
        write_blender_ply(dir + file, poses[k]);
    }
    return dir;
}

std::string pose_path(const std::string& dir, size_t k) {
    char file[32];
    std::snprintf(file, sizeof file, "/walk_%03zu.ply", k);
    return dir + file;
}

size_t file_count(const std::string& dir) {
    if (!fs::exists(dir)) return 0;
    return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

nlohmann::json run_json(const std::vector<std::string>& args) {
    RunResult r = run_keybake(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

TEST(KeyframeWindow, ASliceReadsOnlyItsKeyframesAndEqualsTheWholeRun) {
    const std::string in = figure_dir("window_slice", 40, 3000);
    const std::string out = scratch_dir("window_slice_out");
    nlohmann::json whole = run_json({"bake", in, "-o", out + "/whole/f_%04d.ply", "--json", "-q"});
    ASSERT_TRUE(whole["keyframe_window"]["streamed"].get<bool>());
    EXPECT_EQ(whole["keyframe_window"]["support"], 3);
    EXPECT_EQ(whole["keyframe_window"]["read"], 39) << "each keyframe but pose 0 read once";
    EXPECT_LE(whole["keyframe_window"]["held_peak"].get<int>(), 4);
    const int64_t total = whole["total_frames"].get<int64_t>();
    // glTF writes every keyframe: each read once, by the writer.
    nlohmann::json glb = run_json({"bake", in, "-o", out + "/anim.glb", "--json", "-q"});
    EXPECT_TRUE(glb["keyframe_window"]["streamed"].get<bool>());
    EXPECT_EQ(glb["keyframe_window"]["read"], 39);
    EXPECT_TRUE(glb["keyframe_window"]["held_peak"].is_null());
    // --dry-run says which: the window for blended frames, none for glTF.
    RunResult dry = run_keybake({"bake", in, "-o", out + "/dry/f_%04d.ply", "--dry-run"});
    EXPECT_NE(dry.out.find("keyframe window: 3 of 40 keyframes held at once"), std::string::npos)
        << dry.out;
    RunResult dry_glb = run_keybake({"bake", in, "-o", out + "/dry.glb", "--dry-run"});
    EXPECT_NE(dry_glb.out.find("keyframe window: none (glTF"), std::string::npos) << dry_glb.out;
    EXPECT_NE(dry.out.find("keyframes these frames weigh: 0..39 (40 of 40)\n"), std::string::npos)
        << dry.out;
    nlohmann::json dry_json = run_json({"bake", in, "-o", out + "/dry.glb", "--dry-run", "--json"});
    EXPECT_TRUE(dry_json["keyframe_window"].is_null());
    EXPECT_TRUE(dry_json["keyframes_weighed"].is_null()) << "glTF writes every keyframe";
    for (const char* scheme : {"bezier2", "catmull-rom", "linear"}) {
        const std::string dir = out + "/" + scheme;
        const int64_t a = total / 2, b = a + 5;
        nlohmann::json slice =
            run_json({"bake", in, "-o", dir + "/f_%04d.ply", "--scheme", scheme, "--frames",
                      std::to_string(a) + ":" + std::to_string(b), "--json", "-q"});
        // Exactly the keyframes (but pose 0) that frames a..b-1 weigh.
        std::set<uint32_t> used, weighed;
        const auto key_times = whole["key_times"].get<std::vector<double>>();
        const double fps = whole["fps"].get<double>();
        for (int64_t f = a; f < b; ++f)
            for (const KeyWeight& kw : scheme_weights(*parse_scheme(scheme), key_times, f / fps))
                if (weighed.insert(kw.key), kw.key != 0) used.insert(kw.key);
        EXPECT_EQ(slice["keyframe_window"]["read"].get<size_t>(), used.size()) << scheme;
        // --dry-run of the slice names them, pose 0 among them when a frame weighs it.
        const std::vector<std::string> slice_args = {
            "bake",     in,     "-o",       dir + "_dry/f_%04d.ply",
            "--scheme", scheme, "--frames", std::to_string(a) + ":" + std::to_string(b),
            "--dry-run"};
        std::vector<std::string> json_args = slice_args;
        json_args.push_back("--json");
        EXPECT_EQ(run_json(json_args)["keyframes_weighed"].get<std::set<uint32_t>>(), weighed)
            << scheme;
        char line[128];
        std::snprintf(line, sizeof line,
                      "keyframes these frames weigh: %u..%u (%zu of 40); a run reads the others "
                      "for their topology only\n",
                      *weighed.begin(), *weighed.rbegin(), weighed.size());
        RunResult dry_slice = run_keybake(slice_args);
        EXPECT_NE(dry_slice.out.find(line), std::string::npos) << line << dry_slice.out;
        EXPECT_FALSE(fs::exists(dir + "_dry")) << "a dry run writes nothing";
        EXPECT_LE(used.size(), 5u) << scheme;
        EXPECT_LE(slice["keyframe_window"]["held_peak"].get<size_t>(), used.size() + 1) << scheme;
        nlohmann::json ref = run_json(
            {"bake", in, "-o", dir + "_whole/f_%04d.ply", "--scheme", scheme, "--json", "-q"});
        char name[32];
        for (int64_t f = a; f < b; ++f) {
            std::snprintf(name, sizeof name, "/f_%04lld.ply", (long long)f);
            EXPECT_EQ(read_file(dir + name), read_file(dir + "_whole" + name))
                << scheme << " frame " << f;
        }
    }
}

// Peak memory of a slice does not follow the keyframe count: 60 keyframes within 15 % of 10
// (keybake's own peak, --json peak_memory_mib: the test process's pages, which a forked child
// starts with, are not counted).
TEST(KeyframeWindow, ASlicesPeakMemoryIsFlatInTheKeyframeCount) {
    double rss[2] = {0, 0};
    int keys[2] = {10, 60};
    for (int i = 0; i < 2; ++i) {
        const std::string in = figure_dir("window_rss_" + std::to_string(keys[i]), keys[i], 40000);
        const std::string out = scratch_dir("window_rss_out_" + std::to_string(keys[i]));
        RunResult r = run_keybake(
            {"bake", in, "-o", out + "/f_%04d.ply", "--frames", "0:10", "--json", "-q"});
        ASSERT_EQ(r.code, 0) << r.err;
        rss[i] = nlohmann::json::parse(r.out)["peak_memory_mib"].get<double>();
        ASSERT_GT(rss[i], 1.0);
        fs::remove_all(in);
    }
    // Held, the 60 keyframes of 40k vertices alone would add 60 * 40k * 12 bytes = 28 MB.
    EXPECT_LE(double(rss[1]), 1.15 * double(rss[0]))
        << "10 keyframes: " << rss[0] << " MiB, 60: " << rss[1] << " MiB";
}

// Pose 37 of 40 with one face changed: exit 2 naming it before any frame is written, for a
// whole run and for a slice that never uses it; per-frame meshes and PC2 alike.
TEST(KeyframeWindow, ALateDifferentPoseIsExitTwoWithNothingWritten) {
    const std::string in = figure_dir("window_late", 40, 2000);
    {
        Mesh m = make_figure_poses(
            {.keyframes = 40, .target_vertices = 2000, .motion = FigureOptions::Motion::walk})[37];
        std::swap(m.face_indices[0], m.face_indices[1]);  // face 0's corners rotated
        write_blender_ply(pose_path(in, 37), m);
    }
    const std::string out = scratch_dir("window_late_out");
    for (const std::vector<std::string>& extra :
         std::vector<std::vector<std::string>>{{"-o", out + "/whole/f_%04d.ply"},
                                               {"-o", out + "/slice/f_%04d.ply", "--frames", "0:3"},
                                               {"-o", out + "/pc2/anim.pc2", "--frames", "0:3"}}) {
        std::vector<std::string> args = {"bake", in};
        args.insert(args.end(), extra.begin(), extra.end());
        RunResult r = run_keybake(args);
        EXPECT_EQ(r.code, 2) << extra[1];
        EXPECT_NE(r.err.find(pose_path(in, 37)), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("face 0 differs"), std::string::npos) << r.err;
    }
    EXPECT_EQ(file_count(out + "/whole"), 0u);
    EXPECT_EQ(file_count(out + "/slice"), 0u);
    // The PC2 slice checked pose 37 while it baked: not even the folder it made is left.
    EXPECT_FALSE(fs::exists(out + "/pc2"));
}

// A pose written another way (ASCII PLY, its own header) is read whole and compared by
// value: the same topology is accepted and bakes the same frames, byte for byte.
TEST(KeyframeWindow, APoseInAnotherLayoutIsComparedByValue) {
    const std::string in = figure_dir("window_ascii", 12, 800);
    const std::string out = scratch_dir("window_ascii_out");
    nlohmann::json ref = run_json({"bake", in, "-o", out + "/ref/f_%04d.ply", "--json", "-q"});
    {  // pose 7 as ASCII PLY: the same positions (printed exactly), colours and faces
        const Mesh m = read_mesh(pose_path(in, 7));
        ASSERT_TRUE(m.has_colors());
        std::ofstream f(pose_path(in, 7));
        f << "ply\nformat ascii 1.0\ncomment written by hand\nelement vertex " << m.vertex_count()
          << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
             "property uchar green\nproperty uchar blue\nproperty uchar alpha\nelement face "
          << m.face_count() << "\nproperty list uchar int vertex_indices\nend_header\n";
        char v[160];
        for (size_t i = 0; i < m.vertex_count(); ++i) {
            const float* p = &m.positions[3 * i];
            const float* c = &m.colors[4 * i];
            std::snprintf(v, sizeof v, "%.9g %.9g %.9g %d %d %d %d\n", double(p[0]), double(p[1]),
                          double(p[2]), int(std::lround(c[0] * 255)), int(std::lround(c[1] * 255)),
                          int(std::lround(c[2] * 255)), int(std::lround(c[3] * 255)));
            f << v;
        }
        for (size_t face = 0; face < m.face_count(); ++face) {
            f << m.face_offsets[face + 1] - m.face_offsets[face];
            for (uint32_t c = m.face_offsets[face]; c < m.face_offsets[face + 1]; ++c)
                f << ' ' << m.face_indices[c];
            f << '\n';
        }
    }
    nlohmann::json mixed = run_json({"bake", in, "-o", out + "/mixed/f_%04d.ply", "--json", "-q"});
    EXPECT_EQ(mixed["warnings"].size(), 0u) << mixed["warnings"].dump();
    const int64_t frames = ref["frames"].get<int64_t>();
    ASSERT_EQ(mixed["frames"], frames);
    char name[32];
    for (int64_t f = 0; f < frames; ++f) {
        std::snprintf(name, sizeof name, "/f_%04lld.ply", (long long)f);
        ASSERT_EQ(read_file(out + "/mixed" + name), read_file(out + "/ref" + name)) << name;
    }
}

// The 12 poses of a walking 1500-vertex figure with static texture coordinates, written three
// ways into three folders (`prefix` + _bin, _ply, _off): binary PLY, ASCII PLY ("%.9g") and
// STOFF (the same lines), p_000 to p_011.
struct ThreeForms {
    std::string binary, ply, off;
};
ThreeForms write_three_forms(const std::string& prefix) {
    FigureOptions o;
    o.keyframes = 12;
    o.target_vertices = 1500;
    o.motion = FigureOptions::Motion::walk;
    std::vector<Mesh> poses = make_figure_poses(o);
    const std::string binary = scratch_dir(prefix + "_bin"), ply = scratch_dir(prefix + "_ply"),
                      off = scratch_dir(prefix + "_off");
    char name[32];
    for (size_t k = 0; k < poses.size(); ++k) {
        Mesh& m = poses[k];
        m.colors.clear();
        const size_t n = m.vertex_count();
        m.uvs.resize(2 * n);
        for (size_t i = 0; i < n; ++i)  // static texture coordinates
            m.uvs[2 * i] = float(i % 37) / 37.0f, m.uvs[2 * i + 1] = float(i % 91) / 91.0f;
        std::snprintf(name, sizeof name, "/p_%03zu.ply", k);
        const std::string props = "element vertex " + std::to_string(n) +
                                  "\nproperty float x\nproperty float y\nproperty float z\n"
                                  "property float s\nproperty float t\nelement face " +
                                  std::to_string(m.face_count()) +
                                  "\nproperty list uchar uint vertex_indices\nend_header\n";
        std::string bin = "ply\nformat binary_little_endian 1.0\n" + props;
        for (size_t i = 0; i < n; ++i) {
            const float v[5] = {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2],
                                m.uvs[2 * i], m.uvs[2 * i + 1]};
            bin.append(reinterpret_cast<const char*>(v), sizeof v);
        }
        for (size_t f = 0; f < m.face_count(); ++f) {
            bin += char(m.face_offsets[f + 1] - m.face_offsets[f]);
            bin.append(reinterpret_cast<const char*>(&m.face_indices[m.face_offsets[f]]),
                       4 * (m.face_offsets[f + 1] - m.face_offsets[f]));
        }
        write_file(binary + name, bin);
        std::string a = "ply\nformat ascii 1.0\n" + props;
        std::string b =
            "STOFF\n" + std::to_string(n) + " " + std::to_string(m.face_count()) + " 0\n";
        char line[160];
        for (size_t i = 0; i < n; ++i) {
            const float* q = &m.positions[3 * i];
            std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g %.9g\n", double(q[0]),
                          double(q[1]), double(q[2]), double(m.uvs[2 * i]),
                          double(m.uvs[2 * i + 1]));
            a += line, b += line;
        }
        for (size_t f = 0; f < m.face_count(); ++f) {
            std::string face = std::to_string(m.face_offsets[f + 1] - m.face_offsets[f]);
            for (uint32_t c = m.face_offsets[f]; c < m.face_offsets[f + 1]; ++c)
                face += " " + std::to_string(m.face_indices[c]);
            a += face + "\n", b += face + "\n";
        }
        write_file(ply + name, a);
        std::snprintf(name, sizeof name, "/p_%03zu.off", k);
        write_file(off + name, b);
    }
    return {binary, ply, off};
}

// The same poses as binary PLY, ASCII PLY ("%.9g": every float exactly) and STOFF bake the
// same frames, byte for byte, a slice and a whole run alike: a text keyframe entering the
// window has its x y z read from its lines by the readers' own number parser.
TEST(KeyframeWindow, TextPosesBakeTheFramesOfBinaryOnes) {
    const auto [binary, ply, off] = write_three_forms("window_text");
    const std::string out = scratch_dir("window_text_out");
    for (const char* frames : {"0:400", "30:40"}) {
        std::vector<std::string> dirs;
        for (const std::string& in : {binary, ply, off}) {
            const std::string to = out + "/" + fs::path(in).filename().string() + frames;
            nlohmann::json j =
                run_json({"bake", in, "-o", to + "/f_%04d.ply", "--frames", frames, "--json"});
            EXPECT_EQ(j["keyframe_window"]["checked_whole"], 0) << in;
            // The slice's poses it does not read are checked while it bakes.
            EXPECT_EQ(j["keyframe_window"]["checked_while_baking"],
                      std::string(frames) == "30:40" ? 6 : 0)
                << in << " " << frames;
            dirs.push_back(to);
        }
        ASSERT_GE(file_count(dirs[0]), 10u);
        for (const auto& entry : fs::directory_iterator(dirs[0])) {
            const std::string f = entry.path().filename().string();
            const std::string want = read_file(entry.path().string());
            EXPECT_TRUE(read_file(dirs[1] + "/" + f) == want) << "ASCII PLY " << frames << " " << f;
            EXPECT_TRUE(read_file(dirs[2] + "/" + f) == want) << "STOFF " << frames << " " << f;
        }
    }
    // glTF, which reads every keyframe as it writes its morph target: the same buffers from
    // all three, and in either text form a late pose with two corners of a face swapped, or
    // cut short, is exit 2 naming it, with nothing written (no temporary left either).
    std::vector<std::string> glbs;
    for (const std::string& in : {binary, ply, off}) {
        const std::string to = out + "/" + fs::path(in).filename().string() + ".glb";
        RunResult r = run_keybake({"bake", in, "-o", to, "-q"});
        EXPECT_EQ(r.code, 0) << r.err;
        glbs.push_back(read_file(to));
    }
    // The buffers (the JSON names the mesh after the file).
    auto buffers = [](const std::string& glb) {
        uint32_t json = 0;
        if (glb.size() >= 20) std::memcpy(&json, glb.data() + 12, 4);
        return glb.size() >= 20 + size_t(json) ? glb.substr(20 + json) : std::string();
    };
    ASSERT_GT(buffers(glbs[0]).size(), 1000u);
    EXPECT_TRUE(buffers(glbs[1]) == buffers(glbs[0])) << "ASCII PLY";
    EXPECT_TRUE(buffers(glbs[2]) == buffers(glbs[0])) << "STOFF";
    for (const std::string& in : {ply, off}) {
        const std::string pose = in + (in == ply ? "/p_009.ply" : "/p_009.off");
        const std::string text = read_file(pose);
        const std::string spaced = text.substr(0, text.size() - 1) + " \n";  // a blank added
        std::string face = text;
        const size_t last = face.rfind('\n', face.size() - 2) + 1;  // the last face's line
        const size_t first_index = face.find(' ', last) + 1, second = face.find(' ', first_index);
        face = face.substr(0, first_index) +
               face.substr(second + 1, face.find(' ', second + 1) - second - 1) + " " +
               face.substr(first_index, second - first_index) +
               face.substr(face.find(' ', second + 1));
        const std::string cut = text.substr(0, text.find('\n', text.size() / 3));
        const std::pair<std::string, const char*> cases[] = {{face, "face"}, {cut, "line"}};
        for (const auto& [bad, said] : cases) {
            write_file(pose, bad);
            const std::string to = out + "/bad.glb";
            RunResult r = run_keybake({"bake", in, "-o", to});
            EXPECT_EQ(r.code, 2) << pose << ": " << r.err;
            EXPECT_NE(r.err.find(pose + ": "), std::string::npos) << r.err;
            EXPECT_NE(r.err.find(said), std::string::npos) << r.err;
            EXPECT_FALSE(fs::exists(to));
            // A slice that never reads the pose, which its check finds while the slice bakes
            // (held frames and all): the same error, no frame, no temporary, and not the
            // folders its frames made either.
            const std::string frames = out + "/bad_slice/frames";
            RunResult slice = run_keybake(
                {"bake", in, "-o", frames + "/f_%04d.ply", "--frames", "30:40", "--threads", "2"});
            EXPECT_EQ(slice.code, 2) << pose << ": " << slice.err;
            EXPECT_EQ(slice.err, r.err);
            EXPECT_FALSE(fs::exists(out + "/bad_slice")) << pose;
            // With -n and a frame already there, an error the slice meets before that check
            // ends: still the pose's error, as a whole run gives it, and the frame kept.
            fs::create_directories(frames);
            write_file(frames + "/f_0030.ply", "kept");
            RunResult kept =
                run_keybake({"bake", in, "-o", frames + "/f_%04d.ply", "--frames", "30:40", "-n"});
            EXPECT_EQ(kept.code, 2) << pose << ": " << kept.err;
            EXPECT_EQ(kept.err, r.err);
            EXPECT_EQ(read_file(frames + "/f_0030.ply"), "kept");
            EXPECT_EQ(file_count(frames), 1u);
            fs::remove_all(out + "/bad_slice");
        }
        write_file(pose, spaced);  // the same faces, written otherwise: read whole, and bakes
        RunResult r = run_keybake({"bake", in, "-o", out + "/blank.glb", "-q"});
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_TRUE(buffers(read_file(out + "/blank.glb")) == buffers(glbs[0])) << pose;
        // So does a slice, its check done again before its first frame: the same frames.
        const std::string blank = out + "/blank_slice";
        nlohmann::json j = run_json(
            {"bake", in, "-o", blank + "/f_%04d.ply", "--frames", "30:40", "--json", "-q"});
        EXPECT_EQ(j["keyframe_window"]["checked_while_baking"], 0) << pose;
        EXPECT_EQ(j["keyframe_window"]["checked_whole"], 1) << pose;
        ASSERT_EQ(file_count(blank), 10u) << pose;
        for (const auto& entry : fs::directory_iterator(blank))
            EXPECT_TRUE(
                read_file(entry.path().string()) ==
                read_file(out + "/window_text_bin30:40/" + entry.path().filename().string()))
                << pose << " " << entry.path();
        write_file(pose, text);
        // Two poses cut short, one the slice reads (p_005) and one it does not (p_002): the
        // error is the first one's, as a whole run gives it.
        const std::string ext = in == ply ? ".ply" : ".off";
        const std::string p2 = in + "/p_002" + ext, p5 = in + "/p_005" + ext;
        const std::string t2 = read_file(p2), t5 = read_file(p5);
        write_file(p2, t2.substr(0, t2.find('\n', t2.size() / 3)));
        write_file(p5, t5.substr(0, t5.find('\n', t5.size() / 3)));
        RunResult whole = run_keybake({"bake", in, "-o", out + "/two/f_%04d.ply"});
        EXPECT_EQ(whole.code, 2) << whole.err;
        EXPECT_NE(whole.err.find(p2 + ": "), std::string::npos) << whole.err;
        RunResult two =
            run_keybake({"bake", in, "-o", out + "/two/f_%04d.ply", "--frames", "30:40"});
        EXPECT_EQ(two.code, 2) << two.err;
        EXPECT_EQ(two.err, whole.err);
        EXPECT_FALSE(fs::exists(out + "/two"));
        write_file(p2, t2);
        write_file(p5, t5);
    }
    for (const auto& entry : fs::recursive_directory_iterator(out))  // no temporary left
        EXPECT_EQ(entry.path().filename().string().find("kbtmp"), std::string::npos)
            << entry.path();
}

// A pose no frame of a slice reads has its topology checked, not its values (what a binary
// PLY's check always was): with an x that does not read (nan) it is exit 2 naming it for a
// whole run and for a slice that reads it, while a slice that never reads it bakes the frames
// it bakes without it (per-frame meshes and PC2, checked while baking). A vertex
// line with a value more is no vertex record: exit 2 for that slice too, as the whole run.
TEST(KeyframeWindow, APoseNoFrameReadsHasItsTopologyCheckedNotItsValues) {
    const auto [binary, ply, off] = write_three_forms("window_values");
    const std::string out = scratch_dir("window_values_out");
    RunResult ref =
        run_keybake({"bake", binary, "-o", out + "/ref/f_%04d.ply", "--frames", "30:40", "-q"});
    ASSERT_EQ(ref.code, 0) << ref.err;
    ASSERT_EQ(file_count(out + "/ref"), 10u);
    RunResult ref_pc2 =
        run_keybake({"bake", binary, "-o", out + "/ref.pc2", "--frames", "30:40", "-q"});
    ASSERT_EQ(ref_pc2.code, 0) << ref_pc2.err;
    // The ten frames in `dir` are the reference's, byte for byte.
    auto expect_ref_frames = [&](const std::string& dir, const std::string& in) {
        ASSERT_EQ(file_count(dir), 10u) << in;
        for (const auto& entry : fs::directory_iterator(dir))
            EXPECT_TRUE(read_file(entry.path().string()) ==
                        read_file(out + "/ref/" + entry.path().filename().string()))
                << in << " " << entry.path();
    };
    for (const std::string& in : {binary, ply, off}) {
        const std::string pose = in + (in == off ? "/p_002.off" : "/p_002.ply");
        const std::string good = read_file(pose);
        // The first vertex: its x a NaN, or its line's first token "nan".
        const size_t first =
            in == off ? good.find('\n', good.find('\n') + 1) + 1 : good.find("end_header\n") + 11;
        std::string bad = good;
        if (in == binary) {
            const float nan = std::numeric_limits<float>::quiet_NaN();
            std::memcpy(&bad[first], &nan, 4);
        } else {
            bad.replace(first, bad.find(' ', first) - first, "nan");
        }
        write_file(pose, bad);
        RunResult whole = run_keybake({"bake", in, "-o", out + "/whole/f_%04d.ply"});
        EXPECT_EQ(whole.code, 2) << in << ": " << whole.err;
        EXPECT_NE(whole.err.find(pose + ": "), std::string::npos) << whole.err;
        // A text pose's values are checked before the first frame when a frame reads it; a
        // binary pose's when it enters the window (the frames before it are kept).
        if (in != binary) {
            EXPECT_EQ(file_count(out + "/whole"), 0u) << in;
        }
        RunResult reads =
            run_keybake({"bake", in, "-o", out + "/reads/f_%04d.ply", "--frames", "0:10"});
        EXPECT_EQ(reads.code, 2) << in << ": " << reads.err;
        EXPECT_NE(reads.err.find(pose + ": "), std::string::npos) << reads.err;
        if (in != binary) {
            EXPECT_EQ(file_count(out + "/reads"), 0u) << in;
        }
        fs::remove_all(out + "/whole");
        fs::remove_all(out + "/reads");
        const std::string slice = out + "/slice";
        nlohmann::json j = run_json(
            {"bake", in, "-o", slice + "/f_%04d.ply", "--frames", "30:40", "--json", "-q"});
        EXPECT_EQ(j["keyframe_window"]["checked_whole"], 0) << in;
        EXPECT_EQ(j["keyframe_window"]["checked_while_baking"], 6) << in;
        expect_ref_frames(slice, in);
        fs::remove_all(slice);
        // PC2 commits its file once that check has passed too: the same samples.
        nlohmann::json pc2 =
            run_json({"bake", in, "-o", out + "/slice.pc2", "--frames", "30:40", "--json", "-q"});
        EXPECT_EQ(pc2["keyframe_window"]["checked_while_baking"], 6) << in;
        EXPECT_TRUE(read_file(out + "/slice.pc2") == read_file(out + "/ref.pc2")) << in;
        fs::remove(out + "/slice.pc2");
        // With another pose the slice does not read written otherwise (the same topology:
        // read whole), the slice still bakes: its check is done again with the poses it does
        // not read checked for their topology only, as before the first frame.
        {
            const std::string other = in + (in == off ? "/p_003.off" : "/p_003.ply");
            const std::string kept = read_file(other);
            write_file(other, in == binary ? "ply\ncomment written otherwise" + kept.substr(3)
                                           : kept.substr(0, kept.size() - 1) + " \n");
            const std::string again = out + "/again";
            nlohmann::json j2 = run_json(
                {"bake", in, "-o", again + "/f_%04d.ply", "--frames", "30:40", "--json", "-q"});
            EXPECT_EQ(j2["keyframe_window"]["checked_whole"], 1) << in;
            expect_ref_frames(again, in);
            fs::remove_all(again);
            write_file(other, kept);
        }
        // glTF reads every keyframe for its morph targets, a slice's too.
        RunResult glb =
            run_keybake({"bake", in, "-o", out + "/slice.glb", "--frames", "30:40", "-q"});
        EXPECT_EQ(glb.code, 2) << in << ": " << glb.err;
        EXPECT_NE(glb.err.find(pose + ": "), std::string::npos) << glb.err;
        EXPECT_FALSE(fs::exists(out + "/slice.glb")) << in;
        if (in != binary) {
            std::string more = good;
            more.insert(more.find(' ', first), " 0");  // after x
            write_file(pose, more);
            RunResult whole_more = run_keybake({"bake", in, "-o", out + "/whole/f_%04d.ply"});
            EXPECT_EQ(whole_more.code, 2) << in << ": " << whole_more.err;
            EXPECT_NE(whole_more.err.find(pose + ": "), std::string::npos) << whole_more.err;
            for (const char* to : {"/more/f_%04d.ply", "/more.pc2"}) {
                RunResult r = run_keybake({"bake", in, "-o", out + to, "--frames", "30:40"});
                EXPECT_EQ(r.code, 2) << in << to << ": " << r.err;
                EXPECT_EQ(r.err, whole_more.err) << in << to;
            }
            EXPECT_FALSE(fs::exists(out + "/more")) << in;
            EXPECT_FALSE(fs::exists(out + "/more.pc2")) << in;
        }
        write_file(pose, good);
    }
}

// Texture coordinates are static like the faces: a late pose whose UVs differ (binary PLY,
// same header and faces as pose 0) is exit 2 naming it, with nothing written, whether its
// coordinates are adjacent (x y z s t) or apart (x y z u nx ny nz v: two runs of a record).
TEST(KeyframeWindow, ALatePoseWithOtherTextureCoordinatesIsExitTwo) {
    for (const bool apart : {false, true}) {
        const std::string in = scratch_dir(apart ? "window_uv_apart" : "window_uv");
        // A strip of quads, 200 vertices, with s t (or u, a normal, v); pose k moves along z.
        auto write = [&](const std::string& path, float z, float uv_shift) {
            const int n = 100;
            std::string body;
            auto put = [&body](const void* p, size_t bytes) {
                body.append(static_cast<const char*>(p), bytes);
            };
            for (int i = 0; i < n; ++i)
                for (int row = 0; row < 2; ++row) {
                    const float x = float(i), y = float(row), u = float(i) / n;
                    const float v = float(row) + (i == 60 ? uv_shift : 0.0f);
                    const float adjacent[5] = {x, y, z * float(i % 7), u, v};
                    const float split[8] = {x, y, z * float(i % 7), u, 0, 0, 1, v};
                    if (apart)
                        put(split, sizeof split);
                    else
                        put(adjacent, sizeof adjacent);
                }
            for (int i = 0; i + 1 < n; ++i) {
                unsigned char c = 4;
                int f[4] = {2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1};
                put(&c, 1);
                put(f, sizeof f);
            }
            std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                                 std::to_string(2 * n) +
                                 "\nproperty float x\nproperty float y\nproperty float z\n" +
                                 (apart ? "property float u\nproperty float nx\nproperty float ny\n"
                                          "property float nz\nproperty float v\n"
                                        : "property float s\nproperty float t\n") +
                                 "element face " + std::to_string(n - 1) +
                                 "\nproperty list uchar int vertex_indices\nend_header\n";
            write_file(path, header + body);
        };
        for (int k = 0; k < 30; ++k) {
            char name[32];
            std::snprintf(name, sizeof name, "/strip_%02d.ply", k);
            write(in + name, 0.1f * float(k), k == 26 ? 0.25f : 0.0f);
        }
        const std::string out = scratch_dir(apart ? "window_uv_apart_out" : "window_uv_out");
        for (const char* to : {"/ok/f_%04d.ply", "/ok/anim.pc2"}) {
            RunResult ok = run_keybake({"bake", in, "-o", out + to, "--frames", "0:2"});
            EXPECT_EQ(ok.code, 2) << to << ": " << ok.err;
            EXPECT_NE(ok.err.find("strip_26.ply"), std::string::npos) << ok.err;
            EXPECT_NE(ok.err.find("texture coordinates of vertex 120"), std::string::npos)
                << ok.err;
            EXPECT_FALSE(fs::exists(out + "/ok")) << to;
        }
        // The same poses with pose 26's UVs restored bake, the 27 poses the slice does not
        // read compared with pose 0's faces and texture coordinates while it bakes (none read
        // whole).
        write(in + "/strip_26.ply", 2.6f, 0.0f);
        for (const char* to : {"/good/f_%04d.ply", "/good/anim.pc2"}) {
            nlohmann::json good =
                run_json({"bake", in, "-o", out + to, "--frames", "0:2", "--json", "-q"});
            EXPECT_EQ(good["keyframe_window"]["checked_while_baking"], 27) << to;
            EXPECT_EQ(good["keyframe_window"]["checked_whole"], 0) << to;
        }
        EXPECT_EQ(file_count(out + "/good"), 4u);  // two frames, the PC2 and its rest mesh
    }
}

}  // namespace
}  // namespace kb::test

namespace kb::test {
namespace {

// A later pose that is pose 0's file cut short, or with a face index out of range, is read
// whole after its bytes differ: exit 2 naming it, nothing written.
TEST(KeyframeWindow, ALatePoseCutShortOrWithABadIndexIsExitTwo) {
    const std::string in = figure_dir("window_hostile", 8, 600);
    const std::string first = read_file(pose_path(in, 0));
    const size_t header = first.find("end_header\n") + 11;
    const std::string out = scratch_dir("window_hostile_out");
    struct Case {
        const char* what;
        std::string bytes;
    };
    std::string bad_index = first;
    // The last face's last index (uint32, little-endian) set past the vertex count.
    const uint32_t huge = 0x7fffffff;
    std::memcpy(bad_index.data() + bad_index.size() - 4, &huge, 4);
    for (const Case& c : {Case{"cut short", first.substr(0, header + (first.size() - header) / 2)},
                          Case{"bad index", bad_index}}) {
        write_file(pose_path(in, 6), c.bytes);
        RunResult r = run_keybake({"bake", in, "-o", out + "/f_%04d.ply", "--frames", "0:2"});
        EXPECT_EQ(r.code, 2) << c.what << ": " << r.err;
        EXPECT_NE(r.err.find(pose_path(in, 6)), std::string::npos) << c.what << ": " << r.err;
        EXPECT_EQ(file_count(out), 0u) << c.what;
    }
}

}  // namespace
}  // namespace kb::test

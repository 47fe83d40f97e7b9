// Hostile input through the keybake binary (docs/reliability.md): every class of the shared hostile
// corpus (files that break OpenMesh 9's readers; not part of this repository), reproduced
// by files written here, and the other malformed inputs a pipeline meets. Each refused
// input must give exit 2 and one message that names the file, the place (line or byte
// offset) and the problem, write no output, and stay within a small address space
// (RLIMIT_AS) and resident set: a reader that trusts
// a count in a file and allocates for it fails here with "out of memory" (exit 1) instead.
// Inputs that are unusual but valid (CRLF, no final newline, odd but legal faces) must load
// exactly.
// This file: the RefusedInput test (its PLY and OFF cases are in hostile_ply_cli_test.cpp
// and hostile_off_cli_test.cpp), pose sets, timing options, directories and lists, files
// cut at every byte, and what is odd but valid.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "io/mesh_reader.h"
#include "tests/cli/hostile_inputs.h"
#include "tests/support/fixtures.h"

namespace kb::hostile {
namespace {

TEST_P(RefusedInput, ExitTwoNamesFileAndPlaceWritesNothingAndStaysSmall) {
    const Refused& c = GetParam();
    std::string dir = test::scratch_dir("hostile_" + c.name);
    for (int k = 0; k < 3; ++k)
        test::write_test_ply(dir + "/k" + std::to_string(k) + ".ply", tetra_mesh(1 + 0.1f * k));
    std::string path = dir + "/" + c.file;
    if (!c.file.empty()) test::write_file(path, c.bytes);
    std::string starts = c.starts.empty() && !c.file.empty() ? path + ": " : c.starts;

    const std::string out = dir + "/out";
    for (const std::string& output : test::every_bake_output(out)) {
        std::vector<std::string> args = {"bake", dir + "/k0.ply"};
        args.push_back(c.file.empty() ? dir + "/k1.ply" : path);
        args.push_back(dir + "/k2.ply");
        // --device cpu: a CUDA driver reserves far more address space than RLIMIT_AS allows.
        args.insert(args.end(), {"-o", output, "--threads", "2", "--device", "cpu"});
        args.insert(args.end(), c.args.begin(), c.args.end());
        expect_refused(run_bounded(args), starts, c.contains, "bake -o " + output);
        EXPECT_EQ(files_under(out), std::vector<std::string>{}) << "a refused bake wrote output";
    }
    if (c.info && !c.file.empty())
        expect_refused(run_bounded({"info", path}), starts, c.contains, "info");
#ifdef KEYBAKE_HAS_RENDER
    // render reads the poses with the same code; it loads the renderer (OSMesa, LLVM,
    // OpenImageIO: ~0.7 s, ~1 GiB of address space) first, so it gets a larger bound, and
    // the ASan build, where bake and info already run every case, leaves it out.
    if (c.info && !c.file.empty() && !test::address_sanitizer_build()) {
        test::RunOptions o;
        o.address_space_bytes = kRenderAddressSpace;
        auto r = test::run_keybake({"render", dir + "/k0.ply", path, dir + "/k2.ply", "-o",
                                    out + "/f_%04d.png", "--threads", "2", "--device", "cpu"},
                                   o);
        expect_refused(r, starts, c.contains, "render");
        EXPECT_EQ(files_under(out), std::vector<std::string>{}) << "a refused render wrote output";
    }
#endif
}
// Poses that do not share vertices and faces, and problems with the inputs themselves.
std::vector<Refused> pose_set_cases() {
    std::vector<Refused> v;
    const std::string vertex5 = std::string(kTetraVertexLines) + "1 1 1\n";
    v.push_back({"poses_differ_in_vertex_count",
                 "p.ply",
                 ascii_ply(vertex5, kTetraFaceLines, "5"),
                 "",
                 {"vertex count 5 vs 4 in", "k0.ply"},
                 {},
                 false});
    v.push_back({"poses_differ_in_face_count",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n3 0 3 2\n", "4", "3"),
                 "",
                 {"face count 3 vs 4", "k0.ply"},
                 {},
                 false});
    v.push_back({"poses_differ_in_one_face",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n3 0 2 3\n3 1 2 3\n"),
                 "",
                 {"face 2 differs from", "k0.ply"},
                 {},
                 false});
    v.push_back({"poses_differ_in_face_order",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 1 3\n3 0 2 1\n3 0 3 2\n3 1 2 3\n"),
                 "",
                 {"face 0 differs from", "k0.ply"},
                 {},
                 false});
    v.push_back({"poses_differ_in_polygon_rotation",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 2 1 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
                 "",
                 {"face 0 differs from", "k0.ply"},
                 {},
                 false});
    v.push_back({"pose_with_no_vertices",
                 "p.ply",
                 ascii_ply("", "", "0", "0"),
                 "",
                 {"vertex count 0 vs 4"},
                 {},
                 false});
    return v;
}

// Timing options (docs/schemes.md#timing-errors). The files are fine; the message names the
// option.
std::vector<Refused> timing_cases() {
    std::vector<Refused> v;
    auto add = [&](const std::string& name, std::vector<std::string> args,
                   const std::string& starts, std::vector<std::string> contains) {
        v.push_back({name, "", "", starts, std::move(contains), std::move(args), false});
    };
    add("times_wrong_count", {"--times", "0,1"}, "--times has 2 values for 3 keyframes", {});
    add("times_too_many", {"--times", "0,1,2,3"}, "--times has 4 values for 3 keyframes", {});
    add("times_not_increasing", {"--times", "0,0.5,0.2"}, "--times: value 3 (0.2)",
        {"not greater than value 2 (0.5)"});
    add("times_equal", {"--times", "0,1,1"}, "--times: value 3 (1)", {"not greater"});
    add("times_nan", {"--times", "0,nan,1"}, "--times: value 2: ", {"\"nan\""});
    add("times_inf", {"--times", "0,1,inf"}, "--times: value 3: ", {"\"inf\""});
    add("times_garbage", {"--times", "0,1,2s"}, "--times: value 3: ", {"not a number: \"2s\""});
    add("times_empty_value", {"--times", "0,,1"}, "--times: value 2: ", {"empty value"});
    add("times_and_times_file", {"--times", "0,1,2", "--times-file", "t.txt"},
        "--times and --times-file", {"not both"});
    add("times_file_missing", {"--times-file", "/nonexistent/times.txt"},
        "/nonexistent/times.txt: ", {"cannot open"});
    add("fps_0", {"--fps", "0"}, "--fps must be a finite number greater than 0, got 0", {});
    add("fps_negative", {"--fps", "-24"}, "--fps must be a finite number greater than 0, got -24",
        {});
    add("fps_nan", {"--fps", "nan"}, "--fps", {});
    add("fps_huge", {"--fps", "1e300"}, "--fps 1e+300", {"more than 100000000 frames"});
    add("fps_over_frame_limit", {"--fps", "3e8"}, "--fps 3e+08", {"more than 100000000 frames"});
    add("fps_not_a_number", {"--fps", "fast"}, "", {"--fps", "fast"});
    add("duration_garbage", {"--duration", "abc"}, "", {"--duration"});
    add("frames_out_of_range", {"--frames", "99:"},
        "--frames 99:: start 99 is not below the frame count 13", {"frames are 0 to 12"});
    add("frames_single_out_of_range", {"--frames", "13"}, "--frames 13: start 13", {});
    add("frames_reversed", {"--frames", "5:2"}, "--frames 5:2: start is after end", {});
    add("frames_empty_range", {"--frames", "3:3"}, "--frames 3:3 selects no frames", {});
    add("frames_negative", {"--frames", "-1:5"}, "--frames -1:5: ", {"not a frame number"});
    add("frames_garbage", {"--frames", "a:b"}, "--frames a:b: ", {"not a frame number"});
    add("frames_two_colons", {"--frames", "1:2:3"}, "--frames 1:2:3: ", {"one colon"});
    add("frames_huge", {"--frames", "99999999999999999999:"},
        "--frames 99999999999999999999:: ", {"not a frame number"});
    return v;
}

INSTANTIATE_TEST_SUITE_P(PoseSet, RefusedInput, ::testing::ValuesIn(pose_set_cases()), param_name);
INSTANTIATE_TEST_SUITE_P(Timing, RefusedInput, ::testing::ValuesIn(timing_cases()), param_name);

// ---- Files in a pipeline: directories, lists, times files.

class HostileCli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::scratch_dir(std::string("hostile_") +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        for (int k = 0; k < 3; ++k) test::write_test_ply(pose(k), tetra_mesh(1 + 0.1f * k));
    }
    std::string pose(int k) const { return dir_ + "/k" + std::to_string(k) + ".ply"; }
    std::string out() const { return dir_ + "/out/f_%04d.ply"; }
    std::vector<std::string> bake(std::vector<std::string> inputs,
                                  const std::vector<std::string>& more = {}) const {
        std::vector<std::string> a = {"bake"};
        a.insert(a.end(), inputs.begin(), inputs.end());
        a.insert(a.end(), {"-o", out(), "--threads", "2", "--device", "cpu"});
        a.insert(a.end(), more.begin(), more.end());
        return a;
    }
    void expect_nothing_written() const {
        EXPECT_EQ(files_under(dir_ + "/out"), std::vector<std::string>{});
    }
    std::string dir_;
};

TEST_F(HostileCli, EmptyDirectory) {
    std::string empty = dir_ + "/empty";
    fs::create_directories(empty);
    expect_refused(run_bounded(bake({empty})), empty + ": ", {"no pose files"}, "bake");
    expect_refused(run_bounded({"info", empty}), empty + ": ", {"no pose files"}, "info");
    // Files that are not poses do not count.
    test::write_file(empty + "/notes.txt", "not a pose\n");
    fs::create_directories(empty + "/sub.ply");
    expect_refused(run_bounded(bake({empty})), empty + ": ", {"no pose files"}, "bake");
    expect_nothing_written();
}

// Poses of no vertices would bake into empty files (and glTF without accessors).
TEST_F(HostileCli, PosesWithoutVertices) {
    std::string e = dir_ + "/empty.ply";
    test::write_file(e, ascii_ply("", "", "0", "0"));
    for (const std::string& out : test::every_bake_output(dir_ + "/out")) {
        std::vector<std::string> args = {"bake", e,           e,   e,          "-o",
                                         out,    "--threads", "2", "--device", "cpu"};
        expect_refused(run_bounded(args), e + ": ", {"no vertices"}, out);
    }
    expect_refused(run_bounded(bake({e, pose(1)})), e + ": ", {"no vertices"}, "then a pose");
    expect_nothing_written();
    // `info` reports such a file as it is.
    auto r = run_bounded({"info", e, "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["poses"][0]["vertices"], 0);
}

TEST_F(HostileCli, ListFileNamingAMissingFile) {
    std::string list = dir_ + "/poses.txt";
    test::write_file(list, "# keyframes\nk0.ply\n\nk1.ply\nmissing.ply\nk2.ply\n");
    expect_refused(run_bounded(bake({"@" + list})), list + ": ",
                   {"line 5", "no such file", dir_ + "/missing.ply"}, "bake");
    test::write_file(list, "# nothing\n\n");
    expect_refused(run_bounded(bake({"@" + list})), list + ": ", {"names no poses"}, "bake");
    expect_refused(run_bounded(bake({"@" + dir_ + "/nolist.txt"})),
                   dir_ + "/nolist.txt: ", {"cannot open list file"}, "bake");
    expect_nothing_written();
}

TEST_F(HostileCli, MissingUnreadableAndMistypedPoseFiles) {
    expect_refused(run_bounded(bake({pose(0), dir_ + "/nope.ply", pose(2)})),
                   dir_ + "/nope.ply: ", {"no such file"}, "bake");
    test::write_file(dir_ + "/pose.xyz", "1 2 3\n");
    expect_refused(run_bounded(bake({pose(0), dir_ + "/pose.xyz"})),
                   dir_ + "/pose.xyz: ", {"unknown mesh file type \".xyz\""}, "bake");
    fs::create_directories(dir_ + "/dir.ply/inner");
    test::write_file(dir_ + "/list.txt", "dir.ply\n");
    expect_refused(run_bounded(bake({pose(0), "@" + dir_ + "/list.txt"})),
                   dir_ + "/list.txt: ", {"line 1", "no such file"}, "a directory named in a list");
    expect_nothing_written();
}

TEST_F(HostileCli, TimesFileProblemsNameTheFileAndLine) {
    std::string t = dir_ + "/times.txt";
    test::write_file(t, "0\n0.5\nabc\n");
    expect_refused(run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t})), t + ": ",
                   {"line 3", "not a number: \"abc\""}, "garbage");
    test::write_file(t, "0\r\nnan\r\n1\r\n");
    expect_refused(run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t})), t + ": ",
                   {"line 2", "not a finite number: \"nan\""}, "nan, CRLF");
    test::write_file(t, "# only comments\n\n");
    expect_refused(run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t})), t + ": ",
                   {"no times given"}, "empty");
    test::write_file(t, "0\n1\n");
    expect_refused(run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t})),
                   "--times has 2 values for 3 keyframes", {}, "count");
    test::write_file(t, "0\n2\n1\n");
    expect_refused(run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t})),
                   "--times: value 3 (1) is not greater than value 2 (2)", {}, "order");
    // A huge or binary token is quoted in a few characters, not copied into the message.
    test::write_file(t, "0\n1\n" + std::string(1 << 20, 'x') + "\n");
    auto r = run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t}));
    expect_refused(r, t + ": ", {"line 3", "not a number: \"xxxxxxxx", "...\""}, "long token");
    EXPECT_LT(r.err.size(), 1024u);
    test::write_file(t, std::string("0\n1\n\x01\xff\x00z\n", 9));
    expect_refused(run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t})), t + ": ",
                   {"line 3", "not a number: \"\\x01\\xff\\x00z\""}, "binary token");
    // Larger than any times file: refused before it is all read.
    test::write_file(t, std::string((size_t(16) << 20) + 10, '0'));
    expect_refused(run_bounded(bake({pose(0), pose(1), pose(2)}, {"--times-file", t})), t + ": ",
                   {"over 16 MiB"}, "huge");
    expect_nothing_written();
}

// A binary file cut at every byte offset of its body (and at every 5th of its header):
// never a crash or a silent short mesh, always a message that says where. The runs go
// four at a time (each is a process start and a few milliseconds of work).
void expect_every_truncation_refused(const std::string& dir, const std::string& name,
                                     const std::string& bytes, size_t body) {
    std::vector<size_t> cuts;
    for (size_t cut = 0; cut < bytes.size(); cut += cut < body ? 5 : 1) cuts.push_back(cut);
    std::vector<test::RunResult> results(cuts.size());
    std::vector<std::string> paths(cuts.size());
    std::vector<std::thread> workers;
    for (size_t w = 0; w < 4; ++w)
        workers.emplace_back([&, w] {
            for (size_t i = w; i < cuts.size(); i += 4) {
                paths[i] = dir + "/cut" + std::to_string(cuts[i]) + "_" + name;
                test::write_file(paths[i], bytes.substr(0, cuts[i]));
                results[i] = run_bounded({"info", paths[i]});
            }
        });
    for (std::thread& t : workers) t.join();
    for (size_t i = 0; i < cuts.size(); ++i) {
        const test::RunResult& r = results[i];
        ASSERT_EQ(r.code, 2) << "cut at byte " << cuts[i] << ": " << r.err << r.out;
        ASSERT_EQ(r.err.rfind("Error: " + paths[i] + ": ", 0), 0u) << r.err;
        bool placed = r.err.find("byte ") != std::string::npos ||
                      r.err.find("line ") != std::string::npos ||
                      (cuts[i] == 0 && r.err.find("empty file") != std::string::npos);
        ASSERT_TRUE(placed) << "cut at byte " << cuts[i] << ": no place in " << r.err;
        ASSERT_LT(r.max_rss_kib, kMaxRssKib);
    }
    std::string path = dir + "/" + name;
    test::write_file(path, bytes);
    auto r = run_bounded({"info", path, "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["poses"][0]["vertices"], 4);
}

TEST_F(HostileCli, BinaryPlyTruncatedAtEveryByteOffset) {
    BinaryPly b;
    expect_every_truncation_refused(dir_, "cut.ply", b.bytes(), b.header().size());
}

TEST_F(HostileCli, BinaryOffTruncatedAtEveryByteOffset) {
    expect_every_truncation_refused(dir_, "cut.off", binary_off(kTetraCoords, kTetraFaces), 11);
}

// ---- Valid but unusual: must load exactly, not be refused and not be altered.

// Bakes `bytes` (as `ext`) as all three keyframes and returns frame 0 as read back.
Mesh bake_frame0(const std::string& dir, const std::string& ext, const std::string& bytes) {
    std::string in = dir + "/pose" + ext;
    test::write_file(in, bytes);
    auto r = run_bounded(
        {"bake", in, in, in, "-o", dir + "/o/f_%d.ply", "--threads", "2", "--device", "cpu", "-q"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_LT(r.max_rss_kib, kMaxRssKib);
    return read_mesh(dir + "/o/f_0.ply");
}

TEST_F(HostileCli, CrlfAndMissingFinalNewlineLoadExactly) {
    const Mesh ref = tetra_mesh();
    std::string ply = ascii_ply(kTetraVertexLines, kTetraFaceLines), crlf;
    for (char c : ply) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    for (const std::string& bytes :
         {ply, crlf, ply.substr(0, ply.size() - 1), crlf.substr(0, crlf.size() - 2)}) {
        Mesh m = bake_frame0(dir_, ".ply", bytes);
        EXPECT_EQ(m.positions, ref.positions);
        EXPECT_EQ(m.face_indices, ref.face_indices);
        EXPECT_EQ(m.face_offsets, ref.face_offsets);
    }
    std::string off = ascii_off(kTetraVertexLines, kTetraFaceLines);
    crlf.clear();
    for (char c : off) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    for (const std::string& bytes :
         {off, crlf, off.substr(0, off.size() - 1), crlf.substr(0, crlf.size() - 2)}) {
        Mesh m = bake_frame0(dir_, ".off", bytes);
        EXPECT_EQ(m.positions, ref.positions);
        EXPECT_EQ(m.face_indices, ref.face_indices);
    }
}

// What OpenMesh 9.0 mangles (README: re-added on cloned vertices, or dropped) is kept as is.
TEST_F(HostileCli, OddButLegalFacesAreKeptAsTheyAre) {
    struct Faces {
        const char* what;
        std::string lines;
        std::vector<uint32_t> indices;
    };
    const Faces cases[] = {
        // edge 0-1 shared by three faces
        {"non-manifold edge", "3 0 1 2\n3 1 0 3\n3 0 1 3\n", {0, 1, 2, 1, 0, 3, 0, 1, 3}},
        {"flipped neighbour", "3 0 1 2\n3 0 1 3\n", {0, 1, 2, 0, 1, 3}},
        {"duplicate face", "3 0 1 2\n3 0 1 2\n", {0, 1, 2, 0, 1, 2}},
        {"repeated vertex", "4 0 1 1 2\n", {0, 1, 1, 2}},
        {"isolated vertex", "3 0 1 2\n", {0, 1, 2}},
    };
    for (const Faces& f : cases) {
        int n = 0;
        for (char c : f.lines) n += c == '\n';
        Mesh m = bake_frame0(dir_, ".ply",
                             ascii_ply(kTetraVertexLines, f.lines, "4", std::to_string(n)));
        EXPECT_EQ(m.vertex_count(), 4u) << f.what;
        EXPECT_EQ(m.face_count(), size_t(n)) << f.what;
        EXPECT_EQ(m.face_indices, f.indices) << f.what;
        Mesh o = bake_frame0(
            dir_, ".off", ascii_off(kTetraVertexLines, f.lines, "4 " + std::to_string(n) + " 0"));
        EXPECT_EQ(o.face_indices, f.indices) << f.what << " (OFF)";
    }
}

TEST_F(HostileCli, WideIndexTypesAndDoubleCoordinatesLoadExactly) {
    // (Every combination of every spelling is tests/io/ply_reader_test.cpp's job.)
    const Mesh ref = tetra_mesh();
    struct Types {
        const char *index, *count, *coord;
    };
    for (const Types& t : {Types{"uint", "uchar", "float"}, Types{"ushort", "ushort", "double"},
                           Types{"int32", "uint", "float64"}, Types{"uint32", "int", "float"},
                           Types{"uint16", "uchar", "double"}, Types{"uchar", "uint", "float"}}) {
        BinaryPly b;
        b.index_type = t.index;
        b.count_type = t.count;
        b.coord = t.coord;
        Mesh m = bake_frame0(dir_, ".ply", b.bytes());
        EXPECT_EQ(m.positions, ref.positions) << t.index << " " << t.count << " " << t.coord;
        EXPECT_EQ(m.face_indices, ref.face_indices) << t.index << " " << t.count;
    }
}

// O5: a colour outside its range is clamped, never wrapped or cast out of range.
TEST_F(HostileCli, OutOfRangeColoursAreClamped) {
    std::string off =
        "COFF\n4 1 0\n0 0 0 9. 0 0\n1 0 0 -5 300 0.5\n0 1 0 1e30 0 0\n"
        "0 0 1 0 0 0\n3 0 1 2\n";
    test::write_file(dir_ + "/c.off", off);
    auto r = run_bounded({"info", dir_ + "/c.off", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["poses"][0]["colors"], true);
    Mesh m = bake_frame0(dir_, ".off", off);
    ASSERT_TRUE(m.has_colors());
    for (float c : m.colors) {
        EXPECT_GE(c, 0.0f);
        EXPECT_LE(c, 1.0f);
    }
    // "9." and "300" in one file: 0..255 integers, scaled and clamped.
    EXPECT_NEAR(m.colors[0], 9.0f / 255.0f, 1.0f / 255.0f);
    EXPECT_EQ(m.colors[4], 0.0f);
    EXPECT_EQ(m.colors[5], 1.0f);
    EXPECT_EQ(m.colors[8], 1.0f);
}

// Colours in some poses only: pose 0's are used for every frame, with a warning
// (docs/input.md#across-poses).
TEST_F(HostileCli, ColoursInSomePosesOnlyWarnAndUsePoseZeros) {
    Mesh coloured = tetra_mesh(1.1f);
    coloured.colors.assign(16, 0.5f);
    test::write_test_ply(dir_ + "/c.ply", coloured);
    auto r = run_bounded(bake({pose(0), dir_ + "/c.ply", pose(2)}));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("Warning: " + dir_ + "/c.ply: vertex colours ignored"), std::string::npos)
        << r.err;
    EXPECT_FALSE(read_mesh(dir_ + "/out/f_0000.ply").has_colors());

    test::write_test_ply(dir_ + "/c0.ply", coloured);
    r = run_bounded({"bake", dir_ + "/c0.ply", pose(1), dir_ + "/c.ply", "-o",
                     dir_ + "/o2/f_%d.ply", "--threads", "2", "--device", "cpu"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("Warning: " + pose(1) + ": no vertex colours"), std::string::npos)
        << r.err;
    Mesh last = read_mesh(dir_ + "/o2/f_12.ply");
    ASSERT_TRUE(last.has_colors());
    EXPECT_NEAR(last.colors[0], 0.5f, 1.0f / 255.0f);
}

}  // namespace
}  // namespace kb::hostile

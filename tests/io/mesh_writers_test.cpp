#include "io/mesh_writers.h"

#include <gtest/gtest.h>
#include <algorithm>

#include <cstring>
#include <filesystem>

#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "io/atomic_file.h"
#include "io/mesh_reader.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;

// Three poses of a unit quad + a triangle (polygons of two sizes), with colours.
PoseSet quad_poses(bool colors) {
    PoseSet set;
    for (int k = 0; k < 3; ++k) {
        Mesh m;
        float s = 1.0f + float(k);
        m.positions = {0, 0, 0, s, 0, 0, s, s, 0, 0, s, 0, 0.5f, 0.5f, s};
        if (colors)
            for (int v = 0; v < 5; ++v)
                m.colors.insert(m.colors.end(), {0.1f * float(v), 0.5f, float(k) / 2.0f, 1.0f});
        m.face_offsets = {0, 4, 7};
        m.face_indices = {0, 1, 2, 3, 1, 0, 4};  // consistently wound
        add_pose(set, std::move(m), "k" + std::to_string(k));
    }
    return set;
}

std::vector<std::string> run_sink(const PoseSet& set, FrameSink& sink, FrameRange range) {
    Timeline tl = make_timeline(set.keyframe_count(), 0, {}, 10);  // 0.4 s: 5 frames
    ThreadPool pool(1);
    auto backend = make_cpu_backend(set, pool);
    bake(BakeContext{set, tl, Scheme::linear, range}, *backend, sink);
    return sink.outputs();
}

class FrameMeshes : public ::testing::TestWithParam<std::tuple<std::string, bool>> {};

TEST_P(FrameMeshes, RoundTripThroughOurReaderWithPolygonsAndColours) {
    auto [ext, ascii] = GetParam();
    std::string dir = test::scratch_dir("writers_" + ext.substr(1) + (ascii ? "_ascii" : ""));
    PoseSet set = quad_poses(true);
    auto sink = make_frame_mesh_writer(parse_frame_pattern(dir + "/f_%03d" + ext), "",
                                       *mesh_format_for("f" + ext), ascii);
    auto outputs = run_sink(set, *sink, {1, 5});
    ASSERT_EQ(outputs.size(), 4u);
    EXPECT_EQ(outputs[0], dir + "/f_001" + ext);
    EXPECT_FALSE(fs::exists(dir + "/f_000" + ext));
    // Frame 2 at t = 0.2 s is keyframe 1 exactly (linear).
    Mesh m = read_mesh(dir + "/f_002" + ext);
    ASSERT_EQ(m.vertex_count(), 5u);
    EXPECT_TRUE(std::ranges::equal(m.positions, set.positions[1]));
    EXPECT_EQ(m.face_offsets, set.face_offsets);
    EXPECT_EQ(m.face_indices, set.face_indices);
    if (ext != ".obj") {  // OBJ has no standard vertex colours for our reader
        ASSERT_TRUE(m.has_colors());
        EXPECT_NEAR(m.colors[4 * 3 + 0], 0.3f, 1.0f / 255);
        EXPECT_NEAR(m.colors[4 * 3 + 2], 0.5f, 1.0f / 255);
    }
    // Frame 1 at t = 0.1: halfway between keyframes 0 and 1.
    Mesh half = read_mesh(dir + "/f_001" + ext);
    EXPECT_FLOAT_EQ(half.positions[3], 1.5f);
    for (const auto& entry : fs::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename().string().find(".kbtmp"), std::string::npos)
            << "temporary left: " << entry.path();
}

INSTANTIATE_TEST_SUITE_P(Formats, FrameMeshes,
                         ::testing::Values(std::make_tuple(".ply", false),
                                           std::make_tuple(".ply", true),
                                           std::make_tuple(".off", true),
                                           std::make_tuple(".obj", true)));

TEST(FrameMeshes, BinaryPlyBytesAreExactlyHeaderVerticesFaces) {
    std::string dir = test::scratch_dir("writers_bytes");
    PoseSet set = quad_poses(false);
    auto sink =
        make_frame_mesh_writer(parse_frame_pattern(dir + "/f_%d.ply"), "", MeshFormat::ply, false);
    run_sink(set, *sink, {0, 1});
    std::string bytes = test::read_file(dir + "/f_0.ply");
    size_t header = bytes.find("end_header\n") + 11;
    // 5 vertices x 12 bytes, faces: (1 + 4*4) + (1 + 3*4)
    EXPECT_EQ(bytes.size() - header, 5u * 12 + 17 + 13);
    EXPECT_NE(bytes.find("property list uchar uint vertex_indices"), std::string::npos);
    float x1;
    std::memcpy(&x1, bytes.data() + header + 12, 4);
    EXPECT_EQ(x1, 1.0f);
}

TEST(FrameMeshes, WithoutAFrameFieldOneFrameGoesToTheOneFile) {
    std::string dir = test::scratch_dir("writers_still");
    PoseSet set = quad_poses(false);
    auto sink = make_frame_mesh_writer(std::nullopt, dir + "/still.ply", MeshFormat::ply, false);
    EXPECT_EQ(run_sink(set, *sink, {3, 4}), std::vector<std::string>{dir + "/still.ply"});
    // Frame 3 of 5 at 10 fps is t = 0.3 s, linear between poses 1 (s = 2) and 2 (s = 3).
    EXPECT_FLOAT_EQ(read_mesh(dir + "/still.ply").positions[3], 2.5f);
    EXPECT_EQ(fs::directory_iterator(dir)->path().filename(), "still.ply");  // nothing else

    auto two = make_frame_mesh_writer(std::nullopt, dir + "/two.ply", MeshFormat::ply, false);
    EXPECT_THROW(run_sink(set, *two, {0, 2}), InputError);
}

// Texture coordinates survive per-frame files: PLY "s t" + "comment TextureFile" (relative to
// the frame), OFF's ST prefix, OBJ vt + f v/vt + one MTL naming the texture; the PC2 rest mesh.
TEST(FrameMeshes, TextureCoordinatesAndTheTextureSurvive) {
    std::string dir = test::scratch_dir("writers_uvs");
    PoseSet set = quad_poses(true);
    set.uvs = {0, 0, 1, 0, 1, 1, 0, 1, 0.5f, 0.25f};
    set.texture = dir + "/tex/skin.png";
    for (const char* ext : {".ply", ".off"})
        for (bool ascii : {false, true}) {
            auto sink = make_frame_mesh_writer(parse_frame_pattern(dir + "/f/f_%d" + ext), "",
                                               *mesh_format_for(std::string("f") + ext), ascii);
            run_sink(set, *sink, {2, 3});
            Mesh back = read_mesh(dir + "/f/f_2" + ext);
            EXPECT_EQ(back.uvs, set.uvs) << ext << ascii;
            EXPECT_EQ(back.positions.size(), 15u);
            if (std::string(ext) == ".ply") {
                EXPECT_EQ(back.texture, "../tex/skin.png");
            }
            EXPECT_TRUE(back.has_colors()) << ext;
        }
    auto obj = make_frame_mesh_writer(parse_frame_pattern(dir + "/o/frame_%02d.obj"), "",
                                      MeshFormat::obj, false);
    auto outputs = run_sink(set, *obj, {0, 2});
    EXPECT_EQ(outputs, (std::vector<std::string>{dir + "/o/frame.mtl", dir + "/o/frame_00.obj",
                                                 dir + "/o/frame_01.obj"}));
    EXPECT_EQ(test::read_file(dir + "/o/frame.mtl"),
              "# keybake: the material of the OBJ frames\nnewmtl keybake\nKd 1 1 1\nmap_Kd "
              "../tex/skin.png\n");
    std::string text = test::read_file(dir + "/o/frame_01.obj");
    EXPECT_NE(text.find("mtllib frame.mtl\n"), std::string::npos);
    EXPECT_NE(text.find("vt 0.5 0.25\nusemtl keybake\nf 1/1 2/2 3/3 4/4\nf 2/2 1/1 5/5\n"),
              std::string::npos)
        << text;
    auto pc2 = make_pc2_writer(dir + "/p/anim.pc2");
    run_sink(set, *pc2, {0, 2});
    Mesh rest = read_mesh(dir + "/p/anim.ply");
    EXPECT_EQ(rest.uvs, set.uvs);
    EXPECT_EQ(rest.texture, "../tex/skin.png");
}

TEST(Pc2, HeaderAndFramesMatchTheBlend) {
    std::string dir = test::scratch_dir("pc2");
    PoseSet set = quad_poses(false);
    auto sink = make_pc2_writer(dir + "/sub/anim.pc2");
    auto outputs = run_sink(set, *sink, {1, 5});
    ASSERT_EQ(outputs.size(), 2u);
    EXPECT_EQ(outputs[1], dir + "/sub/anim.ply");
    std::string b = test::read_file(dir + "/sub/anim.pc2");
    ASSERT_EQ(b.size(), 32u + 4 * 5 * 12);
    EXPECT_EQ(std::memcmp(b.data(), "POINTCACHE2\0", 12), 0);
    int32_t version, points, samples;
    float start, rate;
    std::memcpy(&version, b.data() + 12, 4);
    std::memcpy(&points, b.data() + 16, 4);
    std::memcpy(&start, b.data() + 20, 4);
    std::memcpy(&rate, b.data() + 24, 4);
    std::memcpy(&samples, b.data() + 28, 4);
    EXPECT_EQ(version, 1);
    EXPECT_EQ(points, 5);
    EXPECT_EQ(start, 1.0f);
    EXPECT_EQ(rate, 1.0f);
    EXPECT_EQ(samples, 4);
    // Second sample = frame 2 = keyframe 1.
    std::vector<float> frame2(15);
    std::memcpy(frame2.data(), b.data() + 32 + 60, 60);
    EXPECT_TRUE(std::ranges::equal(frame2, set.positions[1]));
    Mesh rest = read_mesh(dir + "/sub/anim.ply");
    EXPECT_TRUE(std::ranges::equal(rest.positions, set.positions[0]));
    EXPECT_EQ(rest.face_indices, set.face_indices);
}

TEST(AtomicFile, NothingAppearsUntilCommitAndAbandonLeavesNoTrace) {
    std::string dir = test::scratch_dir("atomic");
    test::write_file(dir + "/out.bin", "old good output");
    {
        AtomicFile f(dir + "/out.bin");
        f.write("new partial");
        EXPECT_TRUE(fs::exists(f.temp_path()));
        EXPECT_EQ(test::read_file(dir + "/out.bin"), "old good output");
    }  // destroyed without commit
    EXPECT_EQ(test::read_file(dir + "/out.bin"), "old good output");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
    {
        AtomicFile f(dir + "/deep/er/out.bin");
        std::string big(3 << 20, 'x');  // larger than the buffer
        f.write("a");
        f.write(big);
        f.commit();
    }
    EXPECT_EQ(fs::file_size(dir + "/deep/er/out.bin"), (3u << 20) + 1);
}

// sync_every() while the file is written (one sync at a time on its helper thread, the disk
// merely started while one runs): the committed bytes are the written ones, and a file
// abandoned with a sync in flight leaves no temporary.
TEST(AtomicFile, SyncEveryWhileWritingKeepsTheBytesAndTheGuarantees) {
    std::string dir = test::scratch_dir("atomic_sync");
    std::string expected;
    {
        AtomicFile f(dir + "/out.bin");
        f.sync_every(size_t(1) << 18);
        for (int i = 0; i < 40; ++i) {
            std::string block(size_t(1) << 18, char('a' + i % 26));
            f.write(block);
            expected += block;
        }
        f.commit();
    }
    EXPECT_EQ(test::read_file(dir + "/out.bin"), expected);
    {
        AtomicFile f(dir + "/abandoned.bin");
        f.sync_every(1);
        f.write(expected);
        f.flush();
    }  // destroyed without commit, maybe while its sync runs
    EXPECT_FALSE(fs::exists(dir + "/abandoned.bin"));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, UncreatableDirectoryIsAnOutputError) {
    std::string dir = test::scratch_dir("atomic_bad");
    test::write_file(dir + "/file", "x");
    EXPECT_THROW(AtomicFile(dir + "/file/sub/out.ply"), OutputError);
}

}  // namespace
}  // namespace kb

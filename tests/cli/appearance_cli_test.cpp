// Appearance through the keybake binary: texture coordinates and the texture a pose names
// reach the glTF; a texture that is missing is a warning (the bake goes on), one given with
// --texture that cannot be used is exit 2 with nothing written; --no-texture drops both;
// poses whose texture coordinates differ are exit 2 naming the file and the vertex.
#include <gtest/gtest.h>

#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>

#include "io/mesh_reader.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

nlohmann::json gltf_json(const std::string& path) {
    return nlohmann::json::parse(test::read_file(path));
}

TEST(AppearanceCli, EverySpellingReachesTheGltfWithItsTexture) {
    const char* spellings[] = {"s t", "u v", "texture_u texture_v", "texture_s texture_t"};
    for (size_t i = 0; i < std::size(spellings); ++i) {
        const char* spelling = spellings[i];
        std::string d = test::write_textured_quad_poses(
            test::scratch_dir("look_spelling_" + std::to_string(i)), spelling);
        auto r = run_keybake({"bake", d, "-o", d + "/out/a.gltf", "--json", "-q"});
        ASSERT_EQ(r.code, 0) << r.err;
        auto summary = nlohmann::json::parse(r.out);
        EXPECT_EQ(summary["texture"], d + "/quad.png");
        EXPECT_EQ(summary["texture_coordinates"], true);
        auto j = gltf_json(d + "/out/a.gltf");
        EXPECT_EQ(j["meshes"][0]["primitives"][0]["attributes"].count("TEXCOORD_0"), 1u)
            << spelling;
        EXPECT_EQ(j["images"][0]["uri"], "a_basecolor.png");
        EXPECT_EQ(test::read_file(d + "/out/a_basecolor.png"), test::read_file(d + "/quad.png"));
    }
}

TEST(AppearanceCli, TextureProblemsWarnOrFailAsTheyShould) {
    std::string d = test::write_textured_quad_poses(test::scratch_dir("look_problems"));
    fs::rename(d + "/quad.png", d + "/elsewhere.png");
    // Named by the poses but missing: a warning naming it, exit 0, UVs kept.
    auto r = run_keybake({"bake", d, "-o", d + "/o1/a.glb"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("Warning: " + d + "/quad.png: the texture cannot be read"),
              std::string::npos)
        << r.err;
    // --texture that cannot be read or is not an image: exit 2, one line, nothing written.
    test::write_file(d + "/not_an_image.png", "GIF89a...");
    for (const std::string& bad : {d + "/missing.png", d + "/not_an_image.png"}) {
        r = run_keybake({"bake", d, "-o", d + "/o2/a.glb", "--texture", bad});
        EXPECT_EQ(r.code, 2) << bad;
        EXPECT_EQ(r.err.rfind("Error: --texture " + bad + ": ", 0), 0u) << r.err;
        EXPECT_FALSE(fs::exists(d + "/o2"));
    }
    // A header claiming more pixels than keybake accepts is refused before decoding.
    std::string huge = test::read_file(d + "/elsewhere.png");
    huge[16] = char(0x7f);  // IHDR width: 2^30 and more
    test::write_file(d + "/huge.png", huge);
    r = run_keybake({"bake", d, "-o", d + "/o2/a.glb", "--texture", d + "/huge.png"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("outside the 1 to 16384 x 16384"), std::string::npos) << r.err;
    // A truncated PNG and a JPEG with no frame header: exit 2 with --texture, a warning when
    // the poses name them; nothing decoded, small.
    test::write_file(d + "/truncated.png", huge.substr(0, 12));
    test::write_file(d + "/broken.jpg", std::string("\xff\xd8\xff\xe0\x00\x04"
                                                    "ab\xff\xda",
                                                    11));
    for (const char* bad : {"/truncated.png", "/broken.jpg"}) {
        r = run_keybake({"bake", d, "-o", d + "/o2/a.glb", "--texture", d + bad});
        EXPECT_EQ(r.code, 2) << bad << r.err;
        EXPECT_LT(r.max_rss_kib, 100 * 1024);
        EXPECT_FALSE(fs::exists(d + "/o2"));
    }
    EXPECT_NE(run_keybake({"bake", d, "-o", d + "/o2/a.glb", "--texture", d + "/truncated.png"})
                  .err.find("truncated PNG header"),
              std::string::npos);
    EXPECT_NE(run_keybake({"bake", d, "-o", d + "/o2/a.glb", "--texture", d + "/broken.jpg"})
                  .err.find("corrupt JPEG"),
              std::string::npos);
    // --texture gives one; --no-texture drops coordinates and texture.
    r = run_keybake({"bake", d, "-o", d + "/o3/a.gltf", "--texture", d + "/elsewhere.png", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(test::read_file(d + "/o3/a_basecolor.png"), test::read_file(d + "/elsewhere.png"));
    r = run_keybake({"bake", d, "-o", d + "/o4/a.gltf", "--no-texture", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = gltf_json(d + "/o4/a.gltf");
    EXPECT_EQ(j["meshes"][0]["primitives"][0]["attributes"].count("TEXCOORD_0"), 0u);
    EXPECT_EQ(j.count("images"), 0u);
    r = run_keybake({"bake", d, "-o", d + "/o5/a.glb", "--no-texture", "--texture", "x.png"});
    EXPECT_EQ(r.code, 2);
}

TEST(AppearanceCli, PosesWhoseTextureCoordinatesDifferAreExit2) {
    std::string d = test::write_textured_quad_poses(test::scratch_dir("look_differ"));
    std::string pose = test::read_file(d + "/quad_2.ply");
    pose.replace(pose.find("1 1 0.5 1 1"), 11, "1 1 0.5 1 0.5");
    test::write_file(d + "/quad_2.ply", pose);
    auto r = run_keybake({"bake", d, "-o", d + "/out/f_%02d.ply"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "Error: " + d +
                         "/quad_2.ply: texture coordinates of vertex 2 (1, 0.5) differ "
                         "from (1, 1) in " +
                         d + "/quad_0.ply (all poses must share them)\n");
    EXPECT_FALSE(fs::exists(d + "/out"));
}

// MeshLab's per-corner UVs: the seam's vertices split, and every corner of the output keeps
// its source position (in every pose) and UV.
TEST(AppearanceCli, PerCornerUvsSplitAndEveryCornerKeepsPositionAndUv) {
    std::string d = test::scratch_dir("look_corners");
    const float uv[6][2] = {{0, 0}, {0.5f, 0}, {0.5f, 0.5f}, {0.6f, 0}, {0.9f, 0.5f}, {0.6f, 0.5f}};
    for (int k = 0; k < 3; ++k) {
        std::string z = std::to_string(k);
        std::string text =
            "ply\nformat ascii 1.0\ncomment TextureFile skin.png\nelement vertex 4\n"
            "property float x\nproperty float y\nproperty float z\nelement face 2\n"
            "property list uchar int vertex_indices\nproperty list uchar float texcoord\n"
            "end_header\n0 0 " +
            z + "\n1 0 0\n1 1 " + z + "\n0 1 0\n3 0 1 2 6";
        for (int c = 0; c < 3; ++c)
            text += " " + std::to_string(uv[c][0]) + " " + std::to_string(uv[c][1]);
        text += "\n3 0 2 3 6";
        for (int c = 3; c < 6; ++c)
            text += " " + std::to_string(uv[c][0]) + " " + std::to_string(uv[c][1]);
        test::write_file(d + "/p" + z + ".ply", text + "\n");
    }
    auto r = run_keybake({"bake", d, "-o", d + "/out/f_%02d.ply", "--fps", "5", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    const int corner_vertex[6] = {0, 1, 2, 0, 2, 3};
    for (int k = 0; k < 3; ++k) {  // frames 0, 1, 2 at 5 fps are the keyframes (0.2 s apart)
        Mesh m = read_mesh(d + "/out/f_0" + std::to_string(k) + ".ply");
        ASSERT_EQ(m.vertex_count(), 6u);  // vertices 0 and 2 split
        ASSERT_EQ(m.face_indices.size(), 6u);
        for (int c = 0; c < 6; ++c) {
            uint32_t v = m.face_indices[size_t(c)];
            const int src = corner_vertex[c];
            const float want[3] = {float(src == 1 || src == 2), float(src >= 2),
                                   src == 0 || src == 2 ? float(k) : 0.0f};
            for (int a = 0; a < 3; ++a)
                EXPECT_FLOAT_EQ(m.positions[3 * v + size_t(a)], want[a]) << k << " " << c;
            EXPECT_FLOAT_EQ(m.uvs[2 * v], uv[c][0]) << c;
            EXPECT_FLOAT_EQ(m.uvs[2 * v + 1], uv[c][1]) << c;
        }
    }
}

// OBJ + MTL as Blender and MakeHuman export them: vt, f v/vt/vn corners, mtllib + usemtl,
// Kd, d and map_Kd relative to the MTL.
void write_obj_poses(const std::string& d, const std::string& map_kd_line) {
    fs::create_directories(d + "/tex");
    test::write_test_png(d + "/tex/skin.png", 2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 0});
    test::write_file(
        d + "/tex/skin.mtl",
        "# Blender MTL\nnewmtl Skin Material\nKd 0.5 0.25 1\nd 0.75\n" + map_kd_line + "\n");
    for (int k = 0; k < 3; ++k)
        test::write_file(d + "/pose_" + std::to_string(k) + ".obj",
                         "mtllib tex/skin.mtl\no quad\nv 0 0 " + std::to_string(k) +
                             "\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.25 "
                             "1\nvn 0 0 1\nusemtl Skin Material\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 "
                             "3/3/1 4/4/1\n");
}

TEST(AppearanceCli, ObjWithMtlReachesTheGltf) {
    std::string d = test::scratch_dir("look_obj");
    write_obj_poses(d, "map_Kd skin.png");
    auto r = run_keybake({"bake", d, "-o", d + "/out/a.gltf", "--json", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["texture"], d + "/tex/skin.png");
    auto j = gltf_json(d + "/out/a.gltf");
    EXPECT_EQ(j["meshes"][0]["primitives"][0]["attributes"].count("TEXCOORD_0"), 1u);
    EXPECT_EQ(j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"],
              nlohmann::json::array({0.5, 0.25, 1, 0.75}));
    EXPECT_EQ(j["materials"][0]["alphaMode"], "BLEND");
    EXPECT_EQ(test::read_file(d + "/out/a_basecolor.png"), test::read_file(d + "/tex/skin.png"));
    // Per-frame OBJ output keeps the corners' UVs.
    r = run_keybake({"bake", d, "-o", d + "/f/f_%02d.obj", "--fps", "5", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::string frame = test::read_file(d + "/f/f_02.obj");
    EXPECT_NE(frame.find("vt 0.25 1\n"), std::string::npos) << frame;
    EXPECT_NE(test::read_file(d + "/f/f.mtl").find("map_Kd ../tex/skin.png"), std::string::npos);

    // map_Kd options are refused with the line; a missing MTL is a warning.
    std::string o = test::scratch_dir("look_obj_options");
    write_obj_poses(o, "map_Kd -s 2 2 1 skin.png");
    r = run_keybake({"bake", o, "-o", o + "/out/a.glb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("skin.mtl: line 5: map_Kd option -s is not supported"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(o + "/out"));
    fs::remove(o + "/tex/skin.mtl");
    r = run_keybake({"bake", o, "-o", o + "/out/a.glb"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("skin.mtl: the material library cannot be read"), std::string::npos)
        << r.err;
}

}  // namespace
}  // namespace kb

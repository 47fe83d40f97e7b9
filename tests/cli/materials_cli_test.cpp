// Several materials through the keybake binary: OBJ usemtl groups and MeshLab's per-face
// texnumber become one glTF primitive per material, sharing the vertex accessors and the
// morph targets, each with its own indices and material (and texture); per-frame OBJ and PLY
// keep them; poses whose materials differ, and a texnumber out of range, are exit 2.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <sys/wait.h>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/mesh_reader.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

// Two quads side by side: A (x 0..1, material 0) and B (x 2..3, material 1); in pose k the
// top edge of each is at z = 0.25 k. The faces interleave the materials: A's first
// triangle, B as one quad, A's second triangle.
const float kUv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
std::vector<float> quad_pair_positions(int k) {
    const float z = 0.25f * float(k);
    return {0, 0, 0, 1, 0, 0, 1, 1, z, 0, 1, z, 2, 0, 0, 3, 0, 0, 3, 1, z, 2, 1, z};
}
// The triangles each material's primitive must hold (A's two, B's quad as a fan).
const std::vector<uint32_t> kRedTriangles = {0, 1, 2, 0, 2, 3};
const std::vector<uint32_t> kBlueTriangles = {4, 5, 6, 4, 6, 7};

std::string red_png(const std::string& path) {
    return test::write_test_png(path, 2, 2, {255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0});
}
std::string blue_png(const std::string& path) {
    return test::write_test_png(path, 2, 2, {0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 255});
}

std::string vertex_lines(int k, const char* prefix) {
    std::vector<float> p = quad_pair_positions(k);
    std::string s;
    for (size_t v = 0; v < 8; ++v) {
        char line[96];
        std::snprintf(line, sizeof line, "%s%g %g %g\n", prefix, double(p[3 * v]),
                      double(p[3 * v + 1]), double(p[3 * v + 2]));
        s += line;
    }
    return s;
}

// OBJ poses (pose_0.obj ...) with mtllib and two usemtl groups, red.png and blue.png.
std::string write_two_material_obj(const std::string& d, const std::string& red = "Red",
                                   int poses = 3) {
    fs::create_directories(d);
    red_png(d + "/red.png");
    blue_png(d + "/blue.png");
    test::write_file(d + "/two.mtl",
                     "newmtl Red\nKd 1 0.5 0.5\nmap_Kd red.png\nnewmtl Blue\nKd 0.5 0.5 1\n"
                     "d 0.5\nmap_Kd blue.png\nnewmtl Other\nKd 0 1 0\n");
    for (int k = 0; k < poses; ++k)
        test::write_file(d + "/pose_" + std::to_string(k) + ".obj",
                         "mtllib two.mtl\n" + vertex_lines(k, "v ") +
                             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl " + red +
                             "\nf 1/1 2/2 3/3\nusemtl Blue\nf 5/1 6/2 7/3 8/4\nusemtl " + red +
                             "\nf 1/1 3/3 4/4\n");
    return d;
}

// MeshLab's layout: per-corner texcoord lists and a texnumber per face, one TextureFile
// comment per texture.
std::string write_two_texture_ply(const std::string& d, int bad_texnumber = -1) {
    fs::create_directories(d);
    red_png(d + "/red.png");
    blue_png(d + "/blue.png");
    for (int k = 0; k < 3; ++k) {
        std::string text =
            "ply\nformat ascii 1.0\ncomment TextureFile red.png\ncomment TextureFile blue.png\n"
            "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 3\nproperty list uchar int vertex_indices\n"
            "property list uchar float texcoord\nproperty int texnumber\nend_header\n" +
            vertex_lines(k, "");
        auto corner = [](int c) {
            return " " + std::to_string(kUv[c][0]) + " " + std::to_string(kUv[c][1]);
        };
        text += "3 0 1 2 6" + corner(0) + corner(1) + corner(2) + " 0\n";
        text += "4 4 5 6 7 8" + corner(0) + corner(1) + corner(2) + corner(3) + " " +
                std::to_string(bad_texnumber >= 0 && k == 1 ? bad_texnumber : 1) + "\n";
        text += "3 0 2 3 6" + corner(0) + corner(2) + corner(3) + " 0\n";
        test::write_file(d + "/p" + std::to_string(k) + ".ply", text);
    }
    return d;
}

tinygltf::Model load(const std::string& path) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    bool ok = fs::path(path).extension() == ".glb"
                  ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                  : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    if (!ok) throw std::runtime_error(path + ": tinygltf: " + err + warn);
    return model;
}

// A dense (not sparse) accessor's values: float, or unsigned integer indices.
std::vector<double> read(const tinygltf::Model& model, int index) {
    const tinygltf::Accessor& a = model.accessors.at(size_t(index));
    EXPECT_FALSE(a.sparse.isSparse);
    const tinygltf::BufferView& v = model.bufferViews.at(size_t(a.bufferView));
    const auto& data = model.buffers.at(size_t(v.buffer)).data;
    const int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    const int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    const size_t stride = v.byteStride ? v.byteStride : size_t(n * size);
    std::vector<double> out;
    for (size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < n; ++c) {
            const unsigned char* p =
                &data.at(v.byteOffset + a.byteOffset + i * stride + size_t(c * size));
            uint32_t u = 0;
            float f = 0;
            switch (a.componentType) {
                case TINYGLTF_COMPONENT_TYPE_FLOAT:
                    std::memcpy(&f, p, 4);
                    out.push_back(f);
                    break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                    out.push_back(p[0]);
                    break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                    std::memcpy(&u, p, 2);
                    out.push_back(u);
                    break;
                default:
                    std::memcpy(&u, p, 4);
                    out.push_back(u);
            }
        }
    return out;
}

std::string image_bytes(const tinygltf::Model& model, size_t i) {
    const tinygltf::BufferView& v = model.bufferViews.at(size_t(model.images.at(i).bufferView));
    const auto& data = model.buffers.at(0).data;
    return std::string(data.begin() + long(v.byteOffset),
                       data.begin() + long(v.byteOffset + v.byteLength));
}

// Runs KEYBAKE_GLTF_VALIDATOR on `file`: 0 errors, 0 warnings (skipped when it is not set).
void expect_valid(const std::string& file) {
    const char* script = std::getenv("KEYBAKE_GLTF_VALIDATOR");
    if (!script || !*script) return;
    std::string cmd = "'" + std::string(script) + "' '" + file + "' 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string report;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) report.append(buf, n);
    int status = pclose(p);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << file << "\n" << report;
}

// The structure every two-material file shares: two primitives with the same attributes and
// targets, the right triangles each, and (uncompressed) every sample evaluating to its pose.
void check_two_primitives(const std::string& path, bool compressed) {
    SCOPED_TRACE(path);
    auto j = nlohmann::json::parse(
        test::read_file(fs::path(path).extension() == ".glb" ? path + ".json" : path));
    const auto& prims = j["meshes"][0]["primitives"];
    ASSERT_EQ(prims.size(), 2u);
    EXPECT_EQ(prims[0]["attributes"], prims[1]["attributes"]);
    EXPECT_EQ(prims[0]["targets"], prims[1]["targets"]);
    EXPECT_EQ(prims[0]["targets"].size(), 2u);
    EXPECT_EQ(j["meshes"][0]["weights"].size(), 2u);
    EXPECT_EQ(prims[0]["material"], 0);
    EXPECT_EQ(prims[1]["material"], 1);
    EXPECT_NE(prims[0]["indices"], prims[1]["indices"]);
    EXPECT_EQ(prims[0]["attributes"].count("TEXCOORD_0"), 1u);
    ASSERT_EQ(j["materials"].size(), 2u);
    EXPECT_EQ(j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
    EXPECT_EQ(j["materials"][1]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 1);
    ASSERT_EQ(j["images"].size(), 2u);
    ASSERT_EQ(j["textures"].size(), 2u);
    EXPECT_EQ(j["textures"][1]["source"], 1);
    if (compressed) return;  // tinygltf does not decode meshopt; the validator checks it
    tinygltf::Model model = load(path);
    const auto& mesh = model.meshes.at(0);
    auto as_u32 = [](const std::vector<double>& v) {
        return std::vector<uint32_t>(v.begin(), v.end());
    };
    EXPECT_EQ(as_u32(read(model, mesh.primitives[0].indices)), kRedTriangles);
    EXPECT_EQ(as_u32(read(model, mesh.primitives[1].indices)), kBlueTriangles);
    // UVs (v flipped) and positions: base + sum_k w_k target_k at each sample is the pose
    // (frames 0, 1, 2 at 5 fps are the keyframes).
    const auto& prim = mesh.primitives[0];
    std::vector<double> uv = read(model, prim.attributes.at("TEXCOORD_0"));
    ASSERT_EQ(uv.size(), 16u);
    for (size_t v = 0; v < 8; ++v) {
        EXPECT_EQ(uv[2 * v], kUv[v % 4][0]);
        EXPECT_EQ(uv[2 * v + 1], 1.0 - kUv[v % 4][1]);
    }
    std::vector<double> base = read(model, prim.attributes.at("POSITION"));
    std::vector<std::vector<double>> targets;
    for (const auto& t : prim.targets) targets.push_back(read(model, t.at("POSITION")));
    const tinygltf::AnimationSampler& s = model.animations.at(0).samplers.at(0);
    std::vector<double> weights = read(model, s.output);
    ASSERT_EQ(weights.size() % 2, 0u);
    ASSERT_GE(weights.size() / 2, 3u);
    for (int k = 0; k < 3; ++k) {
        std::vector<float> want = quad_pair_positions(k);
        for (size_t i = 0; i < 24; ++i) {
            double x = base[i];
            for (size_t t = 0; t < 2; ++t) x += weights[2 * size_t(k) + t] * targets[t][i];
            EXPECT_NEAR(x, want[i], 1e-6) << "frame " << k << " value " << i;
        }
    }
}

// The JSON chunk of a .glb, written beside it for check_two_primitives.
void extract_glb_json(const std::string& glb) {
    std::string b = test::read_file(glb);
    ASSERT_GT(b.size(), 20u);
    uint32_t length = 0;
    std::memcpy(&length, b.data() + 12, 4);
    test::write_file(glb + ".json", b.substr(20, length));
}

void check_baked_files(const std::string& d) {
    const std::string red = test::read_file(d + "/red.png"),
                      blue = test::read_file(d + "/blue.png");
    for (const char* name : {"a.glb", "a.gltf", "c.glb"}) {
        const std::string out = d + "/out/" + name;
        std::vector<std::string> args = {"bake", d,          "-o",  out, "--fps",
                                         "5",    "--sparse", "off", "-q"};
        if (name[0] == 'c') args.push_back("--compress");
        auto r = run_keybake(args);
        ASSERT_EQ(r.code, 0) << r.err;
        if (fs::path(out).extension() == ".glb") extract_glb_json(out);
        check_two_primitives(out, name[0] == 'c');
        expect_valid(out);
    }
    tinygltf::Model glb = load(d + "/out/a.glb");
    ASSERT_EQ(glb.images.size(), 2u);
    EXPECT_EQ(image_bytes(glb, 0), red);  // embedded byte for byte, one per texture
    EXPECT_EQ(image_bytes(glb, 1), blue);
    auto j = nlohmann::json::parse(test::read_file(d + "/out/a.gltf"));
    EXPECT_EQ(j["images"][0]["uri"], "a_basecolor_0.png");
    EXPECT_EQ(j["images"][1]["uri"], "a_basecolor_1.png");
    EXPECT_EQ(test::read_file(d + "/out/a_basecolor_0.png"), red);
    EXPECT_EQ(test::read_file(d + "/out/a_basecolor_1.png"), blue);
}

TEST(MaterialsCli, ObjUsemtlGroupsBecomePrimitivesSharingAccessorsAndTargets) {
    std::string d = write_two_material_obj(test::scratch_dir("materials_obj"));
    check_baked_files(d);
    auto j = nlohmann::json::parse(test::read_file(d + "/out/a.gltf"));
    EXPECT_EQ(j["materials"][0]["name"], "Red");
    EXPECT_EQ(j["materials"][1]["name"], "Blue");
    EXPECT_EQ(j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"],
              nlohmann::json::array({1, 0.5, 0.5, 1}));
    EXPECT_EQ(j["materials"][1]["pbrMetallicRoughness"]["baseColorFactor"],
              nlohmann::json::array({0.5, 0.5, 1, 0.5}));
    EXPECT_EQ(j["materials"][0].count("alphaMode"), 0u);
    EXPECT_EQ(j["materials"][1]["alphaMode"], "BLEND");
}

TEST(MaterialsCli, MeshLabTexnumberBecomesPrimitivesSharingAccessorsAndTargets) {
    std::string d = write_two_texture_ply(test::scratch_dir("materials_ply"));
    check_baked_files(d);
    auto j = nlohmann::json::parse(test::read_file(d + "/out/a.gltf"));
    EXPECT_EQ(j["materials"][0]["name"], "red.png");
    EXPECT_EQ(j["materials"][1]["name"], "blue.png");
    EXPECT_EQ(j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"],
              nlohmann::json::array({1, 1, 1, 1}));
}

// Two materials of one texture: one image, both materials use it.
TEST(MaterialsCli, MaterialsSharingATextureShareOneImage) {
    std::string d = write_two_material_obj(test::scratch_dir("materials_shared"));
    std::string mtl = test::read_file(d + "/two.mtl");
    mtl.replace(mtl.find("map_Kd blue.png"), 15, "map_Kd red.png");
    test::write_file(d + "/two.mtl", mtl);
    auto r = run_keybake({"bake", d, "-o", d + "/out/a.glb", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    tinygltf::Model model = load(d + "/out/a.glb");
    ASSERT_EQ(model.images.size(), 1u);
    ASSERT_EQ(model.materials.size(), 2u);
    EXPECT_EQ(model.materials[0].pbrMetallicRoughness.baseColorTexture.index, 0);
    EXPECT_EQ(model.materials[1].pbrMetallicRoughness.baseColorTexture.index, 0);
    expect_valid(d + "/out/a.glb");
}

// Per-frame OBJ: usemtl before each run of one material's faces and one MTL with every
// material; read back, the frames have the poses' materials and faces. PLY frames: one
// TextureFile per texture and texnumber.
TEST(MaterialsCli, FramesKeepTheMaterials) {
    std::string d = write_two_material_obj(test::scratch_dir("materials_frames"));
    auto r = run_keybake({"bake", d, "-o", d + "/f/f_%02d.obj", "--fps", "5", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string mtl = test::read_file(d + "/f/f.mtl");
    EXPECT_EQ(mtl,
              "# keybake: the materials of the OBJ frames\nnewmtl Red\nKd 1 0.5 0.5\nmap_Kd "
              "../red.png\nnewmtl Blue\nKd 0.5 0.5 1\nd 0.5\nmap_Kd ../blue.png\n");
    const std::string frame = test::read_file(d + "/f/f_01.obj");
    EXPECT_NE(frame.find("mtllib f.mtl\n"), std::string::npos) << frame;
    EXPECT_NE(frame.find("usemtl Red\nf 1/1 2/2 3/3\nusemtl Blue\nf 5/5 6/6 7/7 8/8\nusemtl "
                         "Red\nf 1/1 3/3 4/4\n"),
              std::string::npos)
        << frame;
    Mesh source = read_mesh(d + "/pose_1.obj");
    for (int k = 0; k < 3; ++k) {
        Mesh m = read_mesh(d + "/f/f_0" + std::to_string(k) + ".obj");
        ASSERT_EQ(m.materials.size(), 2u);
        EXPECT_EQ(m.face_materials, (std::vector<uint32_t>{0, 1, 0}));
        EXPECT_EQ(m.materials[0].name, "Red");
        EXPECT_EQ(m.materials[1].base_color, (std::vector<float>{0.5f, 0.5f, 1, 0.5f}));
        EXPECT_EQ(fs::path(m.materials[1].texture).filename(), "blue.png");
        EXPECT_EQ(m.face_indices, source.face_indices);
        std::vector<float> want = quad_pair_positions(k);
        EXPECT_EQ(m.positions, want);
    }
    r = run_keybake({"bake", d, "-o", d + "/p/f_%02d.ply", "--fps", "5", "--ascii", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string ply = test::read_file(d + "/p/f_02.ply");
    EXPECT_NE(ply.find("comment TextureFile ../red.png\ncomment TextureFile ../blue.png\n"),
              std::string::npos)
        << ply;
    EXPECT_NE(ply.find("property int texnumber\n"), std::string::npos);
    for (bool ascii : {true, false}) {
        if (!ascii) {
            r = run_keybake({"bake", d, "-o", d + "/b/f_%02d.ply", "--fps", "5", "-q"});
            ASSERT_EQ(r.code, 0) << r.err;
        }
        Mesh m = read_mesh(d + (ascii ? "/p" : "/b") + "/f_02.ply");
        ASSERT_EQ(m.materials.size(), 2u);
        EXPECT_EQ(m.face_materials, (std::vector<uint32_t>{0, 1, 0}));
        EXPECT_EQ(m.materials[0].texture, "../red.png");
        EXPECT_EQ(m.materials[1].texture, "../blue.png");
        EXPECT_EQ(m.positions, quad_pair_positions(2));
    }
    // OFF carries no materials: the frames are written, without them.
    r = run_keybake({"bake", d, "-o", d + "/o/f_%02d.off", "--fps", "5", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(read_mesh(d + "/o/f_00.off").materials.empty());
}

TEST(MaterialsCli, PosesWhoseMaterialsDifferAreExit2NamingThePose) {
    std::string d = write_two_material_obj(test::scratch_dir("materials_differ"));
    // pose_2 uses "Other" where the others use "Red".
    write_two_material_obj(d + "/tmp", "Other");
    fs::rename(d + "/tmp/pose_2.obj", d + "/pose_2.obj");
    fs::remove_all(d + "/tmp");
    auto r = run_keybake({"bake", d, "-o", d + "/out/a.glb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "Error: " + d + "/pose_2.obj: material 0 is \"Other\", not \"Red\" as in " +
                         d + "/pose_0.obj (all poses must share them, as they share faces)\n");
    EXPECT_FALSE(fs::exists(d + "/out"));

    // The same materials, assigned to other faces.
    std::string e = write_two_material_obj(test::scratch_dir("materials_differ_faces"));
    std::string pose = test::read_file(e + "/pose_1.obj");
    pose.replace(pose.rfind("usemtl Red"), 10, "usemtl Blue");
    test::write_file(e + "/pose_1.obj", pose);
    r = run_keybake({"bake", e, "-o", e + "/out/a.glb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "Error: " + e + "/pose_1.obj: face 2 has material \"Blue\", \"Red\" in " + e +
                         "/pose_0.obj (all poses must share them, as they share faces)\n");

    // PLY: a texnumber past the TextureFile comments names the face; another valid one
    // names the pose.
    std::string p = write_two_texture_ply(test::scratch_dir("materials_texnumber"), 2);
    r = run_keybake({"bake", p, "-o", p + "/out/a.glb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("Error: " + p + "/p1.ply: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("face 1: texnumber 2 out of range (2 TextureFile comments)"),
              std::string::npos)
        << r.err;
    std::string q = write_two_texture_ply(test::scratch_dir("materials_texnumber_other"), 0);
    r = run_keybake({"bake", q, "-o", q + "/out/a.glb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "Error: " + q + "/p1.ply: one material, " + q +
                         "/p0.ply has 2 materials (all poses must share them, as they share "
                         "faces)\n");
    EXPECT_FALSE(fs::exists(q + "/out"));
}

}  // namespace
}  // namespace kb

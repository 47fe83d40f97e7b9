// The glTF writer on streamed pose sets (core/pose_set.h): byte for byte the file a held set
// gives, for every option that changes what is written, and a bake whose peak memory does
// not grow with the number of keyframes.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "core/timeline.h"
#include "io/gltf_writer.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;

struct GridOptions {
    bool colors = false;
    bool changing_colors = false;  // pose k's first vertex a different red
    bool uvs = false;
    bool materials = false;  // two materials, the faces split between them
};

// A w x w grid of quads; pose k lifts a disc of it (the rest stays exactly in place, so
// sparse targets apply) by a wave that moves with k.
Mesh wave_mesh(uint32_t w, int k, const GridOptions& o = {}) {
    Mesh m;
    for (uint32_t y = 0; y < w; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            double u = double(x) / (w - 1), v = double(y) / (w - 1);
            double du = u - 0.4, dv = v - 0.5;
            bool inside = du * du + dv * dv < 0.06;
            float z =
                inside ? float(0.1 * std::sin(6.28 * (u + 0.1 * k)) * std::cos(3.14 * v)) : 0.0f;
            m.positions.insert(m.positions.end(), {float(u), float(v), z});
            if (o.colors) m.colors.insert(m.colors.end(), {float(u), 0.25f, 0.5f, 1.0f});
            if (o.uvs) m.uvs.insert(m.uvs.end(), {float(u), float(v)});
        }
    if (o.changing_colors && k > 0) m.colors[0] = float(k) / 255.0f;
    m.face_offsets = {0};
    for (uint32_t y = 0; y + 1 < w; ++y)
        for (uint32_t x = 0; x + 1 < w; ++x) {
            uint32_t a = y * w + x;
            m.face_indices.insert(m.face_indices.end(), {a, a + 1, a + w + 1, a + w});
            m.face_offsets.push_back(uint32_t(m.face_indices.size()));
            if (o.materials) m.face_materials.push_back(x < w / 2 ? 0 : 1);
        }
    if (o.materials) m.materials = {{"left", {1, 0, 0, 1}, ""}, {"right", {0, 0, 1, 1}, ""}};
    return m;
}

PoseSet wave_poses(int keyframes, uint32_t w, const GridOptions& o = {}) {
    PoseSet set;
    for (int k = 0; k < keyframes; ++k)
        add_pose(set, wave_mesh(w, k, o), "poses/wave_" + std::to_string(k) + ".ply");
    return set;
}

// Bakes `poses` to `path` and returns every output's bytes, then the notes.
std::vector<std::string> bake_bytes(const PoseSet& poses, const std::string& path,
                                    const GltfOptions& options, ThreadPool* reading) {
    Timeline tl = make_timeline(poses.keyframe_count(), 0, {}, 12);
    ThreadPool pool(1);
    auto backend = make_cpu_backend(poses, pool);
    std::vector<std::string> notes;
    auto sink = make_gltf_writer(path, options, &notes, reading);
    bake(BakeContext{poses, tl, Scheme::catmull_rom, {0, tl.frame_count()}}, *backend, *sink);
    std::vector<std::string> out;
    for (const std::string& f : sink->outputs()) out.push_back(test::read_file(f));
    out.insert(out.end(), notes.begin(), notes.end());
    return out;
}

// A held set read on the calling thread, the same set streamed and read on 2, 3 and 8
// threads, and the held set read on 3 write the same bytes (to the same path, so that the
// names in the JSON and the notes are the same too).
void expect_same_files(const PoseSet& held, const GltfOptions& options, const std::string& what) {
    std::string path =
        test::scratch_dir("gltf_stream_" + what) + "/anim" + (options.binary ? ".glb" : ".gltf");
    std::vector<std::string> a = bake_bytes(held, path, options, nullptr);
    ASSERT_FALSE(a.empty()) << what;
    for (int threads : {2, 3, 8}) {
        ThreadPool pool(threads);
        std::vector<std::string> b = bake_bytes(stream_from_memory(held), path, options, &pool);
        EXPECT_TRUE(a == b) << what << ": the streamed set's outputs differ on " << threads
                            << " threads";
    }
    ThreadPool three(3);
    std::vector<std::string> c = bake_bytes(held, path, options, &three);
    EXPECT_TRUE(a == c) << what << ": the pooled held set's outputs differ";
}

TEST(GltfStream, StreamedSetWritesTheHeldSetsBytes) {
    struct Case {
        const char* name;
        GridOptions grid;
        GltfOptions gltf;
    };
    auto with = [](auto set) {
        GltfOptions o;
        set(o);
        return o;
    };
    const std::vector<Case> cases = {
        {"glb", {}, {}},
        {"gltf", {}, with([](GltfOptions& o) { o.binary = false; })},
        {"sparse_on", {}, with([](GltfOptions& o) { o.sparse = GltfOptions::Sparse::on; })},
        {"sparse_off", {}, with([](GltfOptions& o) { o.sparse = GltfOptions::Sparse::off; })},
        {"compress", {}, with([](GltfOptions& o) { o.compress = true; })},
        {"compress_gltf", {true}, with([](GltfOptions& o) {
             o.compress = true;
             o.binary = false;
         })},
        {"exact", {}, with([](GltfOptions& o) { o.curve = GltfOptions::Curve::exact; })},
        {"z_up", {}, with([](GltfOptions& o) { o.z_up = true; })},
        {"colors", {true}, {}},
        {"changing_colors", {true, true}, {}},
        {"uvs", {false, false, true}, {}},
        {"materials", {false, false, false, true}, {}},
        {"materials_compress", {true, false, true, true}, with([](GltfOptions& o) {
             o.compress = true;
         })},
    };
    for (const Case& c : cases)
        for (int keyframes : {2, 7})  // one target; more targets than a batch of 3
            expect_same_files(wave_poses(keyframes, 24, c.grid), c.gltf,
                              std::string(c.name) + "_" + std::to_string(keyframes));
    // Enough faces (per material too) that pose 0 is triangulated in runs on the pool: the
    // same triangles as one run.
    expect_same_files(wave_poses(3, 260), {}, "big");
    expect_same_files(wave_poses(3, 260, {false, false, false, true}), {}, "big_materials");
}

TEST(GltfStream, ChangingColoursAreNotedWhenStreamed) {
    std::string dir = test::scratch_dir("gltf_stream_note");
    ThreadPool pool(2);
    GridOptions o{true, true};
    std::vector<std::string> out =
        bake_bytes(stream_from_memory(wave_poses(4, 8, o)), dir + "/a.glb", {}, &pool);
    ASSERT_EQ(out.size(), 2u);  // the file, one note
    EXPECT_NE(out[1].find("vertex colours change between poses"), std::string::npos) << out[1];
}

TEST(GltfStream, NonFiniteStreamedPoseIsAnInputErrorAndNoFile) {
    std::string dir = test::scratch_dir("gltf_stream_nan");
    PoseSet held = wave_poses(5, 8);
    held.positions[3][7] = NAN;
    for (bool compress : {false, true}) {
        GltfOptions o;
        o.compress = compress;
        ThreadPool pool(2);
        try {
            bake_bytes(stream_from_memory(held), dir + "/a.glb", o, &pool);
            FAIL() << "no InputError";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("poses/wave_3.ply"), std::string::npos)
                << e.what();
            EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
        }
        EXPECT_TRUE(fs::is_empty(dir)) << "compress " << compress;  // no file, no scratch
    }
}

// Threads read the keyframes side by side, each taking the next: of two bad poses the
// error names the earlier, whichever thread finds which first.
TEST(GltfStream, TheEarliestBadPoseIsNamed) {
    std::string dir = test::scratch_dir("gltf_stream_two_nan");
    // The earlier one's last coordinate and the later one's first: the later is found
    // bad sooner.
    PoseSet held = wave_poses(9, 160);
    held.positions[2].back() = NAN;
    held.positions[5][1] = INFINITY;
    for (int threads : {2, 3, 8})
        for (int run = 0; run < 10; ++run) {
            ThreadPool pool(threads);
            try {
                bake_bytes(stream_from_memory(held), dir + "/a.glb", {}, &pool);
                FAIL() << "no InputError";
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find("poses/wave_2.ply"), std::string::npos)
                    << threads << " threads: " << e.what();
            }
            ASSERT_TRUE(fs::is_empty(dir));
        }
}

tinygltf::Model load_glb(const std::string& path) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    if (!loader.LoadBinaryFromFile(&model, &err, &warn, path))
        throw std::runtime_error(path + ": tinygltf: " + err + warn);
    return model;
}

// A dense FLOAT VEC3 accessor's values.
std::vector<float> dense_vec3(const tinygltf::Model& model, int index) {
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    EXPECT_FALSE(a.sparse.isSparse);
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const tinygltf::BufferView& v = model.bufferViews[size_t(a.bufferView)];
    const auto& data = model.buffers[size_t(v.buffer)].data;
    std::vector<float> out(3 * a.count);
    std::memcpy(out.data(), data.data() + v.byteOffset + a.byteOffset, 12 * a.count);
    return out;
}

// `keybake bake` of binary PLY poses to a .glb: peak memory is pose 0 and a few poses being
// read, whatever the number of keyframes, and the file holds every target.
TEST(GltfStream, PeakMemoryDoesNotGrowWithKeyframes) {
    std::string dir = test::scratch_dir("gltf_stream_memory");
    const uint32_t w = 224;  // 50,176 vertices
    std::vector<Mesh> meshes;
    std::vector<std::string> paths;
    for (int k = 0; k < 60; ++k) {
        Mesh m = wave_mesh(w, k);
        for (size_t i = 2; i < m.positions.size(); i += 3)  // every vertex moves
            m.positions[i] += 0.001f * float(k) * m.positions[i - 2];
        char name[32];
        std::snprintf(name, sizeof name, "/in/pose_%02d.ply", k);
        paths.push_back(dir + name);
        if (k == 0) fs::create_directories(dir + "/in");
        test::write_test_ply(paths.back(), m);
        if (k == 0 || k == 41) meshes.push_back(std::move(m));
    }
    auto run = [&](size_t keyframes, const std::string& out) {
        std::vector<std::string> args = {"bake"};
        args.insert(args.end(), paths.begin(), paths.begin() + long(keyframes));
        args.insert(args.end(), {"-o", out, "--threads", "2", "-q"});
        test::RunResult r = test::run_keybake(args);
        EXPECT_EQ(r.code, 0) << r.err;
        return r.max_rss_kib;
    };
    long small = run(10, dir + "/ten.glb"), large = run(60, dir + "/sixty.glb");
    EXPECT_LE(double(large), 1.5 * double(small)) << small << " KiB vs " << large << " KiB";

    tinygltf::Model model = load_glb(dir + "/sixty.glb");
    const auto& prim = model.meshes[0].primitives[0];
    ASSERT_EQ(prim.targets.size(), 59u);
    std::vector<float> base = dense_vec3(model, prim.attributes.at("POSITION"));
    EXPECT_EQ(base, meshes[0].positions);
    std::vector<float> delta = dense_vec3(model, prim.targets[40].at("POSITION"));  // pose 41
    ASSERT_EQ(delta.size(), meshes[1].positions.size());
    for (size_t i = 0; i < delta.size(); ++i)
        ASSERT_EQ(delta[i], meshes[1].positions[i] - meshes[0].positions[i]) << i;
}

}  // namespace
}  // namespace kb

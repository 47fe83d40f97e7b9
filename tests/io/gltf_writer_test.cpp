#include "io/gltf_writer.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/bake.h"
#include "core/error.h"
#include "core/normals.h"
#include "core/thread_pool.h"
#include "core/timeline.h"
#include "core/triangulate.h"
#include "samples/figure/figure.h"
#include "tests/io/gltf_reference.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::diagonal;
using test::figure_poses;
using test::kAllSchemes;
using test::max_error;
using test::pose_name;
using test::reference;

// A w x w grid of quads in the xy plane; pose k lifts the vertices inside a disc
// (`moving` of them) by k / 10 and leaves every other vertex exactly where it was.
PoseSet grid_poses(int keyframes, uint32_t w, bool colors = false) {
    PoseSet set;
    for (int k = 0; k < keyframes; ++k) {
        Mesh m;
        for (uint32_t y = 0; y < w; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                double dx = double(x) - w / 3.0, dy = double(y) - w / 2.0;
                bool inside = dx * dx + dy * dy < w * w / 36.0;
                float z = inside ? float(k) * 0.1f * float(std::cos(0.3 * dx)) : 0.0f;
                m.positions.insert(m.positions.end(), {float(x) / w, float(y) / w, z});
                if (colors)
                    m.colors.insert(m.colors.end(), {float(x) / float(w), 0.25f, 0.5f, 1.0f});
            }
        m.face_offsets = {0};
        for (uint32_t y = 0; y + 1 < w; ++y)
            for (uint32_t x = 0; x + 1 < w; ++x) {
                uint32_t a = y * w + x;
                m.face_indices.insert(m.face_indices.end(), {a, a + 1, a + w + 1, a + w});
                m.face_offsets.push_back(uint32_t(m.face_indices.size()));
            }
        add_pose(set, std::move(m), pose_name(size_t(k)));
    }
    return set;
}

// Appends a keyframe identical to keyframe 0: a morph target that does not move at all.
PoseSet with_still_pose(PoseSet poses) {
    Mesh m;
    m.positions.assign(poses.positions[0].begin(), poses.positions[0].end());
    if (poses.has_colors()) m.colors.assign(poses.colors[0].begin(), poses.colors[0].end());
    m.face_offsets = poses.face_offsets;
    m.face_indices = poses.face_indices;
    add_pose(poses, std::move(m), "poses/still.ply");
    return poses;
}

struct Baked {
    std::vector<std::string> outputs, notes;
    Timeline timeline;
};

Baked bake_gltf(const PoseSet& poses, Scheme scheme, const std::string& path,
                const GltfOptions& options, std::vector<double> times = {}, double fps = 30,
                FrameRange range = {}) {
    Baked b;
    b.timeline = make_timeline(poses.keyframe_count(), 0, times, fps);
    if (range.count() == 0) range = {0, b.timeline.frame_count()};
    ThreadPool pool(1);
    auto backend = make_cpu_backend(poses, pool);
    auto sink = make_gltf_writer(path, options, &b.notes);
    EXPECT_FALSE(sink->needs_positions());
    bake(BakeContext{poses, b.timeline, scheme, range}, *backend, *sink);
    b.outputs = sink->outputs();
    return b;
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

int components(int type) {
    return tinygltf::GetNumComponentsInType(uint32_t(type));
}

double component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? p[0] / 255.0 : p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
    }
    throw std::runtime_error("unexpected component type " + std::to_string(type));
}

// An accessor's values (count x components), with byteStride and sparse substitution.
std::vector<double> read(const tinygltf::Model& model, int index) {
    const tinygltf::Accessor& a = model.accessors.at(size_t(index));
    const int n = components(a.type);
    const int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    std::vector<double> out(a.count * size_t(n), 0.0);
    auto read_view = [&](int view_index, size_t offset, size_t count, int type, int comps,
                         int stride_override) {
        const tinygltf::BufferView& v = model.bufferViews.at(size_t(view_index));
        const auto& data = model.buffers.at(size_t(v.buffer)).data;
        int csize = tinygltf::GetComponentSizeInBytes(uint32_t(type));
        size_t stride = v.byteStride ? v.byteStride : size_t(csize * comps);
        if (stride_override) stride = size_t(stride_override);
        std::vector<double> vals;
        for (size_t i = 0; i < count; ++i)
            for (int c = 0; c < comps; ++c) {
                size_t at = v.byteOffset + offset + i * stride + size_t(c * csize);
                if (at + size_t(csize) > v.byteOffset + v.byteLength)
                    throw std::runtime_error("accessor reads past its buffer view");
                vals.push_back(component(&data.at(at), type, a.normalized));
            }
        return vals;
    };
    if (a.bufferView >= 0)
        out = read_view(a.bufferView, a.byteOffset, a.count, a.componentType, n, 0);
    if (a.sparse.isSparse) {
        auto idx = read_view(a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset),
                             size_t(a.sparse.count), a.sparse.indices.componentType, 1, 0);
        auto val = read_view(a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset),
                             size_t(a.sparse.count), a.componentType, n, size * n);
        for (size_t i = 0; i < idx.size(); ++i) {
            if (i > 0 && !(idx[i] > idx[i - 1])) throw std::runtime_error("sparse indices order");
            for (int c = 0; c < n; ++c)
                out.at(size_t(idx[i]) * size_t(n) + size_t(c)) = val[i * size_t(n) + size_t(c)];
        }
    }
    return out;
}

// The animation's weights at time t, evaluated as a glTF viewer does.
std::vector<double> weights_at(const tinygltf::Model& model, double t) {
    const tinygltf::AnimationSampler& s = model.animations.at(0).samplers.at(0);
    std::vector<double> in = read(model, s.input), out = read(model, s.output);
    const size_t n = in.size();
    const size_t triplet = s.interpolation == "CUBICSPLINE" ? 3 : 1;
    const size_t targets = out.size() / (n * triplet);
    auto value = [&](size_t i, size_t k) {
        return out[(i * triplet + (triplet == 3)) * targets + k];
    };
    std::vector<double> w(targets);
    if (n == 1 || t <= in.front()) {
        for (size_t k = 0; k < targets; ++k) w[k] = value(0, k);
        return w;
    }
    if (t >= in.back()) {
        for (size_t k = 0; k < targets; ++k) w[k] = value(n - 1, k);
        return w;
    }
    size_t i = size_t(std::upper_bound(in.begin(), in.end(), t) - in.begin()) - 1;
    double td = in[i + 1] - in[i], u = (t - in[i]) / td;
    for (size_t k = 0; k < targets; ++k) {
        if (s.interpolation == "LINEAR") {
            w[k] = (1 - u) * value(i, k) + u * value(i + 1, k);
        } else if (s.interpolation == "STEP") {
            w[k] = value(i, k);
        } else {
            double b = out[(i * 3 + 2) * targets + k], a = out[((i + 1) * 3) * targets + k];
            double u2 = u * u, u3 = u2 * u;
            w[k] = (2 * u3 - 3 * u2 + 1) * value(i, k) + td * (u3 - 2 * u2 + u) * b +
                   (-2 * u3 + 3 * u2) * value(i + 1, k) + td * (u3 - u2) * a;
        }
    }
    return w;
}

// base + sum_k w_k * target_k for the primitive's `attribute`, in double.
std::vector<double> evaluate(const tinygltf::Model& model, const std::vector<double>& w,
                             const std::string& attribute = "POSITION") {
    const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
    std::vector<double> out = read(model, prim.attributes.at(attribute));
    for (size_t k = 0; k < prim.targets.size(); ++k) {
        std::vector<double> d = read(model, prim.targets[k].at(attribute));
        for (size_t i = 0; i < out.size(); ++i) out[i] += w[k] * d[i];
    }
    return out;
}

std::vector<std::string> files_in(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// Runs the validator script named by KEYBAKE_GLTF_VALIDATOR on `files`.
struct Validation {
    int code = -1;
    std::string report;
};
Validation validate(const std::vector<std::string>& files) {
    Validation v;
    std::string cmd = "'" + std::string(std::getenv("KEYBAKE_GLTF_VALIDATOR")) + "'";
    for (const auto& f : files) cmd += " '" + f + "'";
    cmd += " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return v;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) v.report.append(buf, n);
    int status = pclose(p);
    v.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return v;
}

TEST(GltfWriter, GlbRoundTripsEveryFrameForEveryScheme) {
    std::string dir = test::scratch_dir("gltf_roundtrip");
    PoseSet poses = figure_poses(6, 1500);
    const double tol = 1e-5 * diagonal(poses);
    for (Scheme s : kAllSchemes) {
        std::string path = dir + "/" + scheme_name(s) + ".glb";
        Baked b = bake_gltf(poses, s, path, {});
        EXPECT_EQ(b.outputs, std::vector<std::string>{path});
        EXPECT_TRUE(b.notes.empty());
        tinygltf::Model model = load(path);
        const auto& sampler = model.animations.at(0).samplers.at(0);
        EXPECT_EQ(sampler.interpolation, "LINEAR");
        std::vector<double> input = read(model, sampler.input);
        ASSERT_EQ(int64_t(input.size()), b.timeline.frame_count());
        for (int64_t f = 0; f < b.timeline.frame_count(); ++f) {
            double t = b.timeline.frame_time(f);
            EXPECT_EQ(input[size_t(f)], double(float(t)));
            std::vector<double> got = evaluate(model, weights_at(model, input[size_t(f)]));
            std::vector<double> want = reference(poses, s, b.timeline.key_times, t);
            ASSERT_LE(max_error(got, want), tol) << scheme_name(s) << " frame " << f;
        }
    }
    EXPECT_EQ(files_in(dir).size(), 6u) << "temporary files left behind";
}

TEST(GltfWriter, StructureMatchesTheSpec) {
    std::string dir = test::scratch_dir("gltf_structure");
    PoseSet poses = figure_poses(5, 1500);
    std::string path = dir + "/anim.glb";
    bake_gltf(poses, Scheme::bezier2, path, {});
    tinygltf::Model model = load(path);
    ASSERT_EQ(model.scenes.size(), 1u);
    ASSERT_EQ(model.nodes.size(), 1u);
    ASSERT_EQ(model.meshes.size(), 1u);
    ASSERT_EQ(model.animations.size(), 1u);
    EXPECT_EQ(model.nodes[0].mesh, 0);
    const tinygltf::Mesh& mesh = model.meshes[0];
    ASSERT_EQ(mesh.primitives.size(), 1u);
    const tinygltf::Primitive& prim = mesh.primitives[0];
    EXPECT_EQ(prim.targets.size(), 4u);
    EXPECT_EQ(mesh.weights, std::vector<double>(4, 0.0));
    for (const auto& t : prim.targets) {
        EXPECT_EQ(t.size(), 2u);
        EXPECT_TRUE(t.count("POSITION") && t.count("NORMAL"));
    }
    // Target names from the pose file stems.
    const tinygltf::Value& names = mesh.extras.Get("targetNames");
    ASSERT_TRUE(names.IsArray());
    ASSERT_EQ(names.ArrayLen(), 4u);
    for (size_t k = 0; k < 4; ++k)
        EXPECT_EQ(names.Get(int(k)).Get<std::string>(), fs::path(pose_name(k + 1)).stem().string());

    const auto& channel = model.animations[0].channels.at(0);
    EXPECT_EQ(channel.target_node, 0);
    EXPECT_EQ(channel.target_path, "weights");

    // Base = keyframe 0, targets = K_k - K_0, exactly as float arithmetic gives them.
    std::vector<double> base = read(model, prim.attributes.at("POSITION"));
    for (size_t i = 0; i < base.size(); ++i) ASSERT_EQ(base[i], double(poses.positions[0][i]));
    for (size_t k = 1; k < 5; ++k) {
        std::vector<double> d = read(model, prim.targets[k - 1].at("POSITION"));
        for (size_t i = 0; i < d.size(); ++i)
            ASSERT_EQ(d[i], double(poses.positions[k][i] - poses.positions[0][i]));
    }
    // Normals: area-weighted from keyframe 0 through the triangulation.
    std::vector<uint32_t> tris = triangulate(poses.positions[0].data(), poses.vertex_count(),
                                             poses.face_offsets, poses.face_indices);
    std::vector<float> n0 = vertex_normals(poses.positions[0].data(), poses.vertex_count(), tris);
    std::vector<double> normal = read(model, prim.attributes.at("NORMAL"));
    for (size_t i = 0; i < normal.size(); ++i) ASSERT_EQ(normal[i], double(n0[i]));
    std::vector<double> idx = read(model, prim.indices);
    ASSERT_EQ(idx.size(), tris.size());
    for (size_t i = 0; i < idx.size(); ++i) ASSERT_EQ(idx[i], double(tris[i]));
    EXPECT_EQ(model.accessors[size_t(prim.indices)].componentType,
              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);

    // Colours: pose 0's, as normalized unsigned bytes.
    const tinygltf::Accessor& ca = model.accessors.at(size_t(prim.attributes.at("COLOR_0")));
    EXPECT_EQ(ca.type, TINYGLTF_TYPE_VEC4);
    EXPECT_TRUE(ca.normalized);
    std::vector<double> col = read(model, prim.attributes.at("COLOR_0"));
    for (size_t i = 0; i < col.size(); ++i) ASSERT_NEAR(col[i], poses.colors[0][i], 0.5 / 255);

    // Every min/max equals the data; POSITION accessors (base and targets) have them.
    std::vector<int> positions = {prim.attributes.at("POSITION")};
    for (const auto& t : prim.targets) positions.push_back(t.at("POSITION"));
    for (int a : positions) EXPECT_EQ(model.accessors[size_t(a)].minValues.size(), 3u);
    for (size_t a = 0; a < model.accessors.size(); ++a) {
        const tinygltf::Accessor& acc = model.accessors[a];
        if (acc.minValues.empty()) continue;
        std::vector<double> v = read(model, int(a));
        int n = components(acc.type);
        for (int c = 0; c < n; ++c) {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = size_t(c); i < v.size(); i += size_t(n))
                lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
            EXPECT_EQ(acc.minValues[size_t(c)], lo) << "accessor " << a;
            EXPECT_EQ(acc.maxValues[size_t(c)], hi) << "accessor " << a;
        }
    }
    // Buffer views: targets set for vertex data and indices, 4-byte aligned.
    for (const auto& attr : prim.attributes) {
        const auto& v = model.bufferViews[size_t(model.accessors[size_t(attr.second)].bufferView)];
        EXPECT_EQ(v.target, TINYGLTF_TARGET_ARRAY_BUFFER) << attr.first;
        EXPECT_GT(v.byteStride, 0u) << attr.first;
    }
    EXPECT_EQ(model.bufferViews[size_t(model.accessors[size_t(prim.indices)].bufferView)].target,
              TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    for (const auto& v : model.bufferViews) EXPECT_EQ(v.byteOffset % 4, 0u);
}

TEST(GltfWriter, GltfWithBinBeside) {
    std::string dir = test::scratch_dir("gltf_text");
    PoseSet poses = figure_poses(4, 800);
    std::string path = dir + "/sub dir/my anim.gltf";  // created; spaces escaped in the uri
    GltfOptions o;
    o.binary = false;
    Baked b = bake_gltf(poses, Scheme::catmull_rom, path, o);
    std::string bin = dir + "/sub dir/my anim.bin";
    EXPECT_EQ(b.outputs, (std::vector<std::string>{path, bin}));
    EXPECT_EQ(gltf_buffer_path(path), bin);
    EXPECT_EQ(files_in(dir + "/sub dir"),
              (std::vector<std::string>{"my anim.bin", "my anim.gltf"}));
    std::string json = test::read_file(path);
    EXPECT_NE(json.find("\"uri\":\"my%20anim.bin\""), std::string::npos);
    tinygltf::Model model = load(path);
    ASSERT_EQ(model.buffers.size(), 1u);
    EXPECT_EQ(model.buffers[0].data.size(), fs::file_size(bin));
    double tol = 1e-5 * diagonal(poses);
    for (int64_t f = 0; f < b.timeline.frame_count(); f += 3) {
        double t = b.timeline.frame_time(f);
        std::vector<double> got = evaluate(model, weights_at(model, double(float(t))));
        ASSERT_LE(max_error(got, reference(poses, Scheme::catmull_rom, b.timeline.key_times, t)),
                  tol);
    }
}

TEST(GltfWriter, ExactCurvesAreExactBetweenFrames) {
    std::string dir = test::scratch_dir("gltf_exact");
    std::vector<double> times = {0, 0.3, 0.5, 1.1, 1.4, 2.0};  // 20 frames at 10 fps
    PoseSet poses = figure_poses(6, 1000);
    const double tol = 1e-5 * diagonal(poses);
    GltfOptions o;
    o.curve = GltfOptions::Curve::exact;
    for (Scheme s : {Scheme::linear, Scheme::bezier2, Scheme::bezier2_through, Scheme::catmull_rom,
                     Scheme::bspline}) {
        std::string path = dir + "/" + scheme_name(s) + ".glb";
        Baked b = bake_gltf(poses, s, path, o, times, 10);
        EXPECT_TRUE(b.notes.empty());
        tinygltf::Model model = load(path);
        const auto& sampler = model.animations.at(0).samplers.at(0);
        EXPECT_EQ(sampler.interpolation, "CUBICSPLINE");
        std::vector<double> input = read(model, sampler.input);
        std::vector<double> bounds = scheme_segment_times(s, times);
        ASSERT_EQ(input.size(), bounds.size()) << scheme_name(s);
        for (size_t i = 0; i < bounds.size(); ++i) EXPECT_EQ(input[i], double(float(bounds[i])));
        for (int i = 0; i <= 400; ++i) {
            double t = 2.0 * i / 400;
            std::vector<double> got = evaluate(model, weights_at(model, t));
            ASSERT_LE(max_error(got, reference(poses, s, times, t)), tol)
                << scheme_name(s) << " t " << t;
        }
    }
    // Cubic global Bézier (4 keyframes) is exact too: one piece.
    PoseSet four = figure_poses(4, 600);
    Baked b = bake_gltf(four, Scheme::bezier, dir + "/bezier4.glb", o);
    tinygltf::Model model = load(dir + "/bezier4.glb");
    EXPECT_EQ(model.animations[0].samplers[0].interpolation, "CUBICSPLINE");
    EXPECT_EQ(read(model, model.animations[0].samplers[0].input).size(), 2u);
    for (int i = 0; i <= 100; ++i) {
        double t = 0.6 * i / 100;
        ASSERT_LE(max_error(evaluate(model, weights_at(model, t)),
                            reference(four, Scheme::bezier, b.timeline.key_times, t)),
                  1e-5 * diagonal(four));
    }
}

TEST(GltfWriter, ExactFallsBackToSampledForHighDegreeBezier) {
    std::string dir = test::scratch_dir("gltf_fallback");
    PoseSet poses = figure_poses(11, 600);
    GltfOptions o;
    o.curve = GltfOptions::Curve::exact;
    Baked b = bake_gltf(poses, Scheme::bezier, dir + "/a.glb", o);
    ASSERT_EQ(b.notes.size(), 1u);
    EXPECT_NE(b.notes[0].find("degree 10"), std::string::npos) << b.notes[0];
    tinygltf::Model model = load(dir + "/a.glb");
    EXPECT_EQ(model.animations[0].samplers[0].interpolation, "LINEAR");
    EXPECT_EQ(int64_t(read(model, model.animations[0].samplers[0].input).size()),
              b.timeline.frame_count());
}

TEST(GltfWriter, FrameRangeAndSingleFrame) {
    std::string dir = test::scratch_dir("gltf_range");
    PoseSet poses = figure_poses(5, 600);
    for (auto curve : {GltfOptions::Curve::sampled, GltfOptions::Curve::exact}) {
        GltfOptions o;
        o.curve = curve;
        Baked b = bake_gltf(poses, Scheme::catmull_rom, dir + "/r.glb", o, {}, 30, {5, 17});
        tinygltf::Model model = load(dir + "/r.glb");
        std::vector<double> input = read(model, model.animations[0].samplers[0].input);
        EXPECT_EQ(input.front(), double(float(b.timeline.frame_time(5))));
        EXPECT_EQ(input.back(), double(float(b.timeline.frame_time(16))));
        for (int64_t f = 5; f < 17; ++f) {
            double t = b.timeline.frame_time(f);
            ASSERT_LE(max_error(evaluate(model, weights_at(model, double(float(t)))),
                                reference(poses, Scheme::catmull_rom, b.timeline.key_times, t)),
                      1e-5 * diagonal(poses));
        }
        bake_gltf(poses, Scheme::catmull_rom, dir + "/one.glb", o, {}, 30, {7, 8});
        tinygltf::Model one = load(dir + "/one.glb");
        EXPECT_EQ(one.animations[0].samplers[0].interpolation, "STEP");
        double t = b.timeline.frame_time(7);
        ASSERT_LE(max_error(evaluate(one, weights_at(one, 0)),
                            reference(poses, Scheme::catmull_rom, b.timeline.key_times, t)),
                  1e-5 * diagonal(poses));
    }
}

TEST(GltfWriter, SparseTargetsRoundTrip) {
    std::string dir = test::scratch_dir("gltf_sparse");
    PoseSet poses = with_still_pose(grid_poses(4, 40));
    const double tol = 1e-5 * diagonal(poses);
    for (auto mode :
         {GltfOptions::Sparse::auto_, GltfOptions::Sparse::on, GltfOptions::Sparse::off}) {
        GltfOptions o;
        o.sparse = mode;
        std::string path = dir + "/s" + std::to_string(int(mode)) + ".glb";
        Baked b = bake_gltf(poses, Scheme::catmull_rom, path, o);
        tinygltf::Model model = load(path);
        const auto& prim = model.meshes[0].primitives[0];
        for (size_t k = 0; k < prim.targets.size(); ++k)
            for (const char* attr : {"POSITION", "NORMAL"}) {
                const auto& a = model.accessors[size_t(prim.targets[k].at(attr))];
                bool still = k == 3;
                if (mode == GltfOptions::Sparse::off) {
                    EXPECT_FALSE(a.sparse.isSparse);
                    EXPECT_GE(a.bufferView, 0);
                } else if (still) {
                    EXPECT_FALSE(a.sparse.isSparse);
                    EXPECT_EQ(a.bufferView, -1) << "an all-zero target needs no data";
                } else {
                    EXPECT_TRUE(a.sparse.isSparse) << attr << " target " << k;
                    EXPECT_EQ(a.bufferView, -1);
                    EXPECT_LT(a.sparse.count, int(a.count));
                }
            }
        for (int64_t f = 0; f < b.timeline.frame_count(); ++f) {
            double t = b.timeline.frame_time(f);
            std::vector<double> got = evaluate(model, weights_at(model, double(float(t))));
            ASSERT_LE(
                max_error(got, reference(poses, Scheme::catmull_rom, b.timeline.key_times, t)), tol)
                << "frame " << f;
        }
        if (mode != GltfOptions::Sparse::auto_) continue;
        // Sparse: much smaller than the dense file.
        GltfOptions dense;
        dense.sparse = GltfOptions::Sparse::off;
        bake_gltf(poses, Scheme::catmull_rom, dir + "/dense.glb", dense);
        EXPECT_LT(fs::file_size(path) * 2, fs::file_size(dir + "/dense.glb"));
    }
}

TEST(GltfWriter, SparseOnlyWhenSmallerInAuto) {
    std::string dir = test::scratch_dir("gltf_sparse_auto");
    PoseSet poses = figure_poses(3, 800);  // every vertex moves
    bake_gltf(poses, Scheme::linear, dir + "/a.glb", {});
    tinygltf::Model model = load(dir + "/a.glb");
    for (const auto& t : model.meshes[0].primitives[0].targets)
        EXPECT_FALSE(model.accessors[size_t(t.at("POSITION"))].sparse.isSparse);
}

TEST(GltfWriter, ZUpIsRotatedInTheData) {
    std::string dir = test::scratch_dir("gltf_zup");
    PoseSet poses = figure_poses(4, 800, true, true);  // Blender's convention
    GltfOptions o;
    o.z_up = true;
    Baked b = bake_gltf(poses, Scheme::bezier2, dir + "/z.glb", o);
    tinygltf::Model model = load(dir + "/z.glb");
    const auto& prim = model.meshes[0].primitives[0];
    std::vector<double> pos = read(model, prim.attributes.at("POSITION"));
    const auto& k0 = poses.positions[0];
    for (size_t v = 0; v < poses.vertex_count(); ++v) {
        ASSERT_EQ(pos[3 * v + 0], k0[3 * v + 0]);
        ASSERT_EQ(pos[3 * v + 1], k0[3 * v + 2]);
        ASSERT_EQ(pos[3 * v + 2], -k0[3 * v + 1]);
    }
    // The figure stands up along +Y in glTF (about 1.8 tall) with its feet on y = 0.
    const auto& pa = model.accessors[size_t(prim.attributes.at("POSITION"))];
    EXPECT_NEAR(pa.maxValues[1], 1.8, 0.15);
    EXPECT_NEAR(pa.minValues[1], 0.0, 0.05);
    // Normals rotated the same way.
    std::vector<uint32_t> tris =
        triangulate(k0.data(), poses.vertex_count(), poses.face_offsets, poses.face_indices);
    std::vector<float> n0 = vertex_normals(k0.data(), poses.vertex_count(), tris);
    std::vector<double> nor = read(model, prim.attributes.at("NORMAL"));
    for (size_t v = 0; v < poses.vertex_count(); ++v) {
        ASSERT_EQ(nor[3 * v + 1], n0[3 * v + 2]);
        ASSERT_EQ(nor[3 * v + 2], -n0[3 * v + 1]);
    }
    for (int64_t f = 0; f < b.timeline.frame_count(); ++f) {
        double t = b.timeline.frame_time(f);
        ASSERT_LE(max_error(evaluate(model, weights_at(model, double(float(t)))),
                            reference(poses, Scheme::bezier2, b.timeline.key_times, t, true)),
                  1e-5 * diagonal(poses));
    }
}

TEST(GltfWriter, IndexTypeIsTheSmallestThatFits) {
    std::string dir = test::scratch_dir("gltf_indices");
    struct Case {
        uint32_t w;
        int type;
    } cases[] = {{15, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE},    // 225 vertices
                 {16, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},   // 256 vertices
                 {255, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},  // 65025 vertices
                 {257, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT}};   // 66049 vertices
    for (const Case& c : cases) {
        PoseSet poses = grid_poses(2, c.w);
        std::string path = dir + "/g" + std::to_string(c.w) + ".glb";
        bake_gltf(poses, Scheme::linear, path, {});
        tinygltf::Model model = load(path);
        const auto& prim = model.meshes[0].primitives[0];
        EXPECT_EQ(model.accessors[size_t(prim.indices)].componentType, c.type) << c.w;
        std::vector<double> idx = read(model, prim.indices);
        EXPECT_EQ(idx.size(), size_t(6) * (c.w - 1) * (c.w - 1));
        EXPECT_EQ(*std::max_element(idx.begin(), idx.end()), double(c.w * c.w - 1));
    }
}

TEST(GltfWriter, TargetNamesAreUnique) {
    std::string dir = test::scratch_dir("gltf_names");
    PoseSet src = grid_poses(4, 4);
    PoseSet poses;
    const char* names[] = {"a/base.ply", "a/smile.ply", "b/smile.ply", "c/smile.off"};
    for (size_t k = 0; k < 4; ++k) {
        Mesh m;
        m.positions.assign(src.positions[k].begin(), src.positions[k].end());
        m.face_offsets = src.face_offsets;
        m.face_indices = src.face_indices;
        add_pose(poses, std::move(m), names[k]);
    }
    bake_gltf(poses, Scheme::linear, dir + "/n.glb", {});
    tinygltf::Model model = load(dir + "/n.glb");
    const tinygltf::Value& v = model.meshes[0].extras.Get("targetNames");
    ASSERT_EQ(v.ArrayLen(), 3u);
    EXPECT_EQ(v.Get(0).Get<std::string>(), "smile");
    EXPECT_EQ(v.Get(1).Get<std::string>(), "smile_2");
    EXPECT_EQ(v.Get(2).Get<std::string>(), "smile_3");
}

TEST(GltfWriter, NotesForManyTargetsAndChangingColours) {
    std::string dir = test::scratch_dir("gltf_notes");
    PoseSet many = grid_poses(66, 3);
    Baked b = bake_gltf(many, Scheme::linear, dir + "/many.glb", {}, {}, 5);
    ASSERT_EQ(b.notes.size(), 1u);
    EXPECT_NE(b.notes[0].find("65 morph targets"), std::string::npos) << b.notes[0];

    PoseSet colored = grid_poses(3, 5, true);
    Baked same = bake_gltf(colored, Scheme::linear, dir + "/same.glb", {});
    EXPECT_TRUE(same.notes.empty());
    colored.colors[2][0] = 0.75f;  // pose 2's colours differ
    Baked differ = bake_gltf(colored, Scheme::linear, dir + "/differ.glb", {});
    ASSERT_EQ(differ.notes.size(), 1u);
    EXPECT_NE(differ.notes[0].find("colour"), std::string::npos) << differ.notes[0];
}

TEST(GltfWriter, FloatColoursUseSixteenBits) {
    std::string dir = test::scratch_dir("gltf_colors16");
    PoseSet poses = grid_poses(2, 5, true);
    for (float& c : poses.colors[0]) c = c * 0.999f + 0.0001f;  // not 8-bit values
    bake_gltf(poses, Scheme::linear, dir + "/c.glb", {});
    tinygltf::Model model = load(dir + "/c.glb");
    const auto& prim = model.meshes[0].primitives[0];
    const auto& a = model.accessors[size_t(prim.attributes.at("COLOR_0"))];
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    std::vector<double> col = read(model, prim.attributes.at("COLOR_0"));
    for (size_t i = 0; i < col.size(); ++i) ASSERT_NEAR(col[i], poses.colors[0][i], 0.6 / 65535);
}

TEST(GltfWriter, PointCloudIsAnInputError) {
    std::string dir = test::scratch_dir("gltf_points");
    PoseSet poses;
    for (int k = 0; k < 3; ++k) {
        Mesh m;
        m.positions = {0, 0, 0, 1, float(k), 0, 0, 1, 0};
        add_pose(poses, std::move(m), "cloud" + std::to_string(k) + ".ply");
    }
    try {
        bake_gltf(poses, Scheme::linear, dir + "/p.glb", {});
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("point cloud"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("cloud0.ply"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(files_in(dir).empty());
}

TEST(GltfWriter, FailedBakeLeavesThePreviousFile) {
    std::string dir = test::scratch_dir("gltf_keep");
    PoseSet poses = grid_poses(3, 5);
    test::write_file(dir + "/a.glb", "previous");
    // A sink that is never finished (the bake failed) writes nothing.
    {
        std::vector<std::string> notes;
        auto sink = make_gltf_writer(dir + "/a.glb", {}, &notes);
        Timeline tl = make_timeline(3, 0, {}, 30);
        sink->begin(BakeContext{poses, tl, Scheme::linear, {0, tl.frame_count()}});
    }
    EXPECT_EQ(test::read_file(dir + "/a.glb"), "previous");
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"a.glb"});
}

// The size budget: a dense .glb of an 11-pose ~20k-vertex figure is within 5% of the
// bytes its positions, normals, colours and indices need.
TEST(GltfWriter, DenseSizeIsCloseToThePayload) {
    std::string dir = test::scratch_dir("gltf_size");
    PoseSet poses = figure_poses(11, 20000);
    GltfOptions dense;
    dense.sparse = GltfOptions::Sparse::off;
    bake_gltf(poses, Scheme::bezier2, dir + "/dense.glb", dense);
    bake_gltf(poses, Scheme::bezier2, dir + "/auto.glb", {});
    tinygltf::Model model = load(dir + "/dense.glb");
    const size_t m = poses.vertex_count(), p = poses.keyframe_count();
    const auto& prim = model.meshes[0].primitives[0];
    const auto& ia = model.accessors[size_t(prim.indices)];
    size_t index_bytes =
        ia.count * size_t(tinygltf::GetComponentSizeInBytes(uint32_t(ia.componentType)));
    size_t payload = p * m * 12 * 2 + m * 4 + index_bytes;
    size_t size = fs::file_size(dir + "/dense.glb");
    std::printf(
        "[ size     ] %zu vertices, %zu poses: payload %zu bytes, dense .glb %zu (%.2f%%), "
        "sparse auto %zu\n",
        m, p, payload, size, 100.0 * double(size) / double(payload),
        size_t(fs::file_size(dir + "/auto.glb")));
    EXPECT_LE(double(size), 1.05 * double(payload));
    EXPECT_LE(fs::file_size(dir + "/auto.glb"), size);
}

// The grid with texture coordinates u = x, v = y and a generated PNG as its texture.
PoseSet textured_grid(const std::string& dir, std::string& png) {
    PoseSet poses = grid_poses(3, 8);
    const size_t m = poses.vertex_count();
    poses.uvs.resize(2 * m);
    for (size_t v = 0; v < m; ++v) {
        poses.uvs[2 * v] = poses.positions[0][3 * v];
        poses.uvs[2 * v + 1] = poses.positions[0][3 * v + 1];
    }
    png = test::write_test_png(dir + "/skin.png", 2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 9, 9, 9});
    poses.texture = dir + "/skin.png";
    return poses;
}

TEST(GltfWriter, TextureCoordinatesAndTheTextureSurvive) {
    std::string dir = test::scratch_dir("gltf_textured");
    std::string png;
    PoseSet poses = textured_grid(dir, png);
    for (bool binary : {true, false}) {
        GltfOptions o;
        o.binary = binary;
        const std::string path = dir + (binary ? "/t.glb" : "/t.gltf");
        Baked b = bake_gltf(poses, Scheme::bezier2, path, o);
        tinygltf::Model model = load(path);
        const auto& prim = model.meshes.at(0).primitives.at(0);
        ASSERT_EQ(prim.attributes.count("TEXCOORD_0"), 1u);
        std::vector<double> uv = read(model, prim.attributes.at("TEXCOORD_0"));
        ASSERT_EQ(uv.size(), poses.uvs.size());
        for (size_t i = 0; i < uv.size(); i += 2) {  // v flipped: glTF's origin is the top left
            EXPECT_EQ(uv[i], poses.uvs[i]);
            EXPECT_EQ(uv[i + 1], double(1.0f - poses.uvs[i + 1]));
        }
        for (const auto& target : prim.targets) EXPECT_EQ(target.count("TEXCOORD_0"), 0u);
        ASSERT_EQ(model.materials.size(), 1u);
        EXPECT_EQ(model.materials[0].pbrMetallicRoughness.baseColorTexture.index, 0);
        ASSERT_EQ(model.textures.size(), 1u);
        ASSERT_EQ(model.samplers.size(), 1u);
        EXPECT_EQ(model.samplers[0].minFilter, 9987);
        EXPECT_EQ(model.samplers[0].wrapS, 10497);
        ASSERT_EQ(model.images.size(), 1u);
        if (binary) {  // embedded byte for byte in the binary chunk
            const auto& view = model.bufferViews.at(size_t(model.images[0].bufferView));
            const auto& data = model.buffers.at(0).data;
            EXPECT_EQ(std::string(data.begin() + long(view.byteOffset),
                                  data.begin() + long(view.byteOffset + view.byteLength)),
                      png);
            EXPECT_EQ(model.images[0].mimeType, "image/png");
            EXPECT_EQ(b.outputs, std::vector<std::string>{path});
        } else {  // beside the .gltf, referenced by a relative URI
            EXPECT_EQ(model.images[0].uri, "t_basecolor.png");
            EXPECT_EQ(test::read_file(dir + "/t_basecolor.png"), png);
            EXPECT_EQ(b.outputs,
                      (std::vector<std::string>{path, dir + "/t_basecolor.png", dir + "/t.bin"}));
        }
    }
    // A texture that vanished since it was checked: a note, the file without it.
    poses.texture = dir + "/gone.png";
    Baked b = bake_gltf(poses, Scheme::bezier2, dir + "/gone.glb", {});
    ASSERT_EQ(b.notes.size(), 1u);
    EXPECT_NE(b.notes[0].find("gone.png"), std::string::npos) << b.notes[0];
    EXPECT_TRUE(load(dir + "/gone.glb").images.empty());
}

TEST(GltfWriter, PassesTheKhronosValidator) {
    const char* script = std::getenv("KEYBAKE_GLTF_VALIDATOR");
    if (!script || !*script)
        GTEST_SKIP() << "KEYBAKE_GLTF_VALIDATOR is not set (path of scripts/validate-gltf.sh)";
    std::string dir = test::scratch_dir("gltf_validator");
    std::vector<std::string> files;
    auto add = [&](const PoseSet& poses, Scheme s, const std::string& name, GltfOptions o,
                   FrameRange range = {}) {
        o.binary = fs::path(name).extension() == ".glb";
        Baked b = bake_gltf(poses, s, dir + "/" + name, o, {}, 30, range);
        files.push_back(b.outputs.front());
    };
    PoseSet figure = figure_poses(11, 3000);
    PoseSet zup = figure_poses(5, 2000, false, true);
    PoseSet grid = with_still_pose(grid_poses(4, 40, true));
    PoseSet tiny = grid_poses(3, 6);
    PoseSet big = grid_poses(2, 257);
    GltfOptions exact;
    exact.curve = GltfOptions::Curve::exact;
    GltfOptions sparse_on, sparse_off, up;
    sparse_on.sparse = GltfOptions::Sparse::on;
    sparse_off.sparse = GltfOptions::Sparse::off;
    up.z_up = true;
    for (Scheme s : kAllSchemes)
        add(figure, s, std::string("figure_") + scheme_name(s) + ".glb", {});
    for (Scheme s : kAllSchemes)
        add(figure, s, std::string("exact_") + scheme_name(s) + ".glb", exact);
    add(figure, Scheme::bezier2, "figure.gltf", {});
    add(zup, Scheme::catmull_rom, "zup.glb", up);
    add(grid, Scheme::catmull_rom, "grid_auto.glb", {});
    add(grid, Scheme::catmull_rom, "grid_on.gltf", sparse_on);
    add(grid, Scheme::catmull_rom, "grid_off.glb", sparse_off);
    add(tiny, Scheme::linear, "tiny.glb", {});
    add(tiny, Scheme::linear, "tiny_sparse.glb", sparse_on);
    add(big, Scheme::linear, "big.glb", {});
    add(figure, Scheme::bezier2, "one_frame.glb", {}, {3, 4});
    std::string png;
    PoseSet textured = textured_grid(dir, png);
    GltfOptions compress;
    compress.compress = true;
    add(textured, Scheme::bezier2, "textured.glb", {});
    add(textured, Scheme::bezier2, "textured.gltf", {});
    add(textured, Scheme::bezier2, "textured_compressed.glb", compress);
    add(figure, Scheme::bspline, "one_frame_exact.glb", exact, {3, 4});
    Validation v = validate(files);
    EXPECT_EQ(v.code, 0) << v.report;
    std::printf("%s", v.report.c_str());
}

}  // namespace
}  // namespace kb

// --compress (KHR_mesh_quantization + EXT_meshopt_compression): the files are decoded here
// independently of the writer, from the JSON and meshoptimizer's decoders, and evaluated as
// a glTF viewer does (node transform included).
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/bake.h"
#include "core/normals.h"
#include "core/thread_pool.h"
#include "core/timeline.h"
#include "core/triangulate.h"
#include "io/gltf_writer.h"
#include "samples/figure/figure.h"
#include "tests/io/gltf_reference.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::diagonal;
using test::figure_poses;
using test::kAllSchemes;
using test::max_error;
using test::reference;

GltfOptions compressed(GltfOptions o = {}) {
    o.compress = true;
    return o;
}

Timeline bake_gltf(const PoseSet& poses, Scheme scheme, const std::string& path,
                   GltfOptions options, FrameRange range = {},
                   std::vector<std::string>* notes = nullptr) {
    options.binary = fs::path(path).extension() == ".glb";
    Timeline timeline = make_timeline(poses.keyframe_count(), 0, {}, 30);
    if (range.count() == 0) range = {0, timeline.frame_count()};
    ThreadPool pool(1);
    auto backend = make_cpu_backend(poses, pool);
    auto sink = make_gltf_writer(path, options, notes);
    bake(BakeContext{poses, timeline, scheme, range}, *backend, *sink);
    return timeline;
}

uint32_t u32(const std::string& s, size_t at) {
    uint32_t v;
    std::memcpy(&v, s.data() + at, 4);
    return v;
}

// A glTF file as a viewer with a meshopt decoder sees it: the JSON and every buffer view's
// bytes, decoded.
struct Decoded {
    json doc;
    std::vector<std::string> buffers;  // the stored buffers (buffer 1, the fallback, is empty)
    std::vector<std::string> views;    // each view's bytes as a viewer reads them

    explicit Decoded(const std::string& path) {
        std::string file = test::read_file(path), bin;
        if (fs::path(path).extension() == ".glb") {
            if (file.size() < 20 || u32(file, 0) != 0x46546C67 || u32(file, 8) != file.size())
                throw std::runtime_error(path + ": not a glb");
            size_t json_length = u32(file, 12);
            doc = json::parse(file.substr(20, json_length));
            size_t at = 20 + json_length;
            if (at < file.size()) {
                EXPECT_EQ(u32(file, at + 4), 0x004E4942u);
                bin = file.substr(at + 8, u32(file, at));
            }
        } else {
            doc = json::parse(file);
        }
        buffers.resize(doc["buffers"].size());
        for (size_t b = 0; b < buffers.size(); ++b) {
            const json& buf = doc["buffers"][b];
            if (buf.contains("uri"))  // the tests' names need no %-decoding
                buffers[b] = test::read_file(
                    (fs::path(path).parent_path() / buf["uri"].get<std::string>()).string());
            else if (b == 0)
                buffers[b] = bin;
        }
        for (const json& v : doc["bufferViews"]) views.push_back(decode(v));
    }

    std::string decode(const json& v) const {
        const size_t length = v["byteLength"];
        if (!v.contains("extensions")) {
            const std::string& b = buffers.at(v["buffer"]);
            return b.substr(v.value("byteOffset", size_t(0)), length);
        }
        const json& e = v["extensions"]["EXT_meshopt_compression"];
        const std::string& b = buffers.at(e["buffer"]);
        const size_t count = e["count"], stride = e["byteStride"];
        EXPECT_EQ(count * stride, length);
        const auto* src =
            reinterpret_cast<const unsigned char*>(b.data()) + e.value("byteOffset", size_t(0));
        const size_t src_length = e["byteLength"];
        EXPECT_LE(e.value("byteOffset", size_t(0)) + src_length, b.size());
        std::string out(count * stride, '\0');
        const std::string mode = e["mode"];
        int rc = -1;
        if (mode == "ATTRIBUTES") {
            rc = meshopt_decodeVertexBuffer(out.data(), count, stride, src, src_length);
        } else if (mode == "TRIANGLES") {
            rc = meshopt_decodeIndexBuffer(out.data(), count, stride, src, src_length);
        }
        if (rc != 0) throw std::runtime_error("meshopt decoding failed: " + e.dump());
        const std::string filter = e.value("filter", std::string("NONE"));
        if (filter == "OCTAHEDRAL") {
            meshopt_decodeFilterOct(out.data(), count, stride);
        } else if (filter == "EXPONENTIAL") {
            meshopt_decodeFilterExp(out.data(), count, stride);
        } else if (filter != "NONE") {
            throw std::runtime_error("unexpected filter " + filter);
        }
        return out;
    }

    // An accessor's values (count x components) as doubles, normalization applied.
    std::vector<double> read(int index) const {
        const json& a = doc["accessors"].at(size_t(index));
        EXPECT_FALSE(a.contains("sparse"));
        const std::string type = a["type"];
        const size_t n = type == "SCALAR" ? 1 : type == "VEC4" ? 4 : type == "VEC3" ? 3 : 0;
        const int component = a["componentType"];
        const bool normalized = a.value("normalized", false);
        const size_t size = component == 5120 || component == 5121   ? 1
                            : component == 5122 || component == 5123 ? 2
                                                                     : 4;
        const size_t count = a["count"];
        std::vector<double> out(count * n, 0.0);
        if (!a.contains("bufferView")) return out;
        const size_t vi = a["bufferView"];
        const json& v = doc["bufferViews"][vi];
        const std::string& data = views[vi];
        const size_t stride = v.value("byteStride", size * n);
        const size_t offset = a.value("byteOffset", size_t(0));
        for (size_t i = 0; i < count; ++i)
            for (size_t c = 0; c < n; ++c) {
                size_t at = offset + i * stride + c * size;
                if (at + size > data.size()) throw std::runtime_error("read past the view");
                const char* p = data.data() + at;
                double x = 0;
                switch (component) {
                    case 5120:
                        x = normalized ? std::max(int8_t(*p) / 127.0, -1.0) : int8_t(*p);
                        break;
                    case 5121:
                        x = normalized ? uint8_t(*p) / 255.0 : uint8_t(*p);
                        break;
                    case 5122: {
                        int16_t s;
                        std::memcpy(&s, p, 2);
                        x = normalized ? std::max(s / 32767.0, -1.0) : s;
                        break;
                    }
                    case 5123: {
                        uint16_t s;
                        std::memcpy(&s, p, 2);
                        x = normalized ? s / 65535.0 : s;
                        break;
                    }
                    case 5125: {
                        uint32_t s;
                        std::memcpy(&s, p, 4);
                        x = s;
                        break;
                    }
                    case 5126: {
                        float f;
                        std::memcpy(&f, p, 4);
                        x = f;
                        break;
                    }
                    default:
                        throw std::runtime_error("component type " + std::to_string(component));
                }
                out[i * n + c] = x;
            }
        return out;
    }

    const json& primitive() const { return doc["meshes"][0]["primitives"][0]; }

    // The animation's weights at time t, as a glTF viewer interpolates them.
    std::vector<double> weights_at(double t) const {
        const json& s = doc["animations"][0]["samplers"][0];
        const std::vector<double> in = read(s["input"]), out = read(s["output"]);
        const std::string interpolation = s["interpolation"];
        const size_t n = in.size(), triplet = interpolation == "CUBICSPLINE" ? 3 : 1;
        const size_t targets = out.size() / (n * triplet);
        auto value = [&](size_t i, size_t k) {
            return out[(i * triplet + (triplet == 3)) * targets + k];
        };
        std::vector<double> w(targets);
        size_t i = t <= in.front() ? 0 : t >= in.back() ? n - 1 : 0;
        if (n == 1 || t <= in.front() || t >= in.back()) {
            for (size_t k = 0; k < targets; ++k) w[k] = value(i, k);
            return w;
        }
        i = size_t(std::upper_bound(in.begin(), in.end(), t) - in.begin()) - 1;
        const double td = in[i + 1] - in[i], u = (t - in[i]) / td, u2 = u * u, u3 = u2 * u;
        for (size_t k = 0; k < targets; ++k) {
            if (interpolation == "LINEAR") {
                w[k] = (1 - u) * value(i, k) + u * value(i + 1, k);
            } else if (interpolation == "STEP") {
                w[k] = value(i, k);
            } else {
                double b = out[(i * 3 + 2) * targets + k], a = out[((i + 1) * 3) * targets + k];
                w[k] = (2 * u3 - 3 * u2 + 1) * value(i, k) + td * (u3 - 2 * u2 + u) * b +
                       (-2 * u3 + 3 * u2) * value(i + 1, k) + td * (u3 - u2) * a;
            }
        }
        return w;
    }

    // base + sum_k w_k target_k of `attribute`, in double; for POSITION, through the node's
    // translation and scale (the floats a viewer reads from the JSON).
    std::vector<double> evaluate(const std::vector<double>& w,
                                 const std::string& attribute = "POSITION") const {
        const json& prim = primitive();
        std::vector<double> out = read(prim["attributes"][attribute]);
        for (size_t k = 0; k < prim["targets"].size(); ++k) {
            std::vector<double> d = read(prim["targets"][k][attribute]);
            for (size_t i = 0; i < out.size(); ++i) out[i] += w[k] * d[i];
        }
        if (attribute != "POSITION") return out;
        const json& node = doc["nodes"][0];
        for (size_t i = 0; i < out.size(); ++i) {
            double s = node.contains("scale") ? double(float(node["scale"][i % 3])) : 1.0;
            double o = node.contains("translation") ? double(float(node["translation"][i % 3])) : 0;
            out[i] = o + s * out[i];
        }
        return out;
    }
};

// The longest side of every keyframe's box.
double longest_side(const PoseSet& poses) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const auto& key : poses.positions)
        for (size_t i = 0; i < key.size(); ++i) {
            lo[i % 3] = std::min(lo[i % 3], double(key[i]));
            hi[i % 3] = std::max(hi[i % 3], double(key[i]));
        }
    return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
}

// Checks every frame (and, with `between`, 4 times between frames) against the scheme in
// double: within 1e-3 of the diagonal (the bound) and within half a grid step times
// sum |w| plus float rounding (the bound docs/gltf.md states). Returns the worst error / diagonal.
double check_frames(const Decoded& d, const PoseSet& poses, Scheme s, const Timeline& tl,
                    bool z_up = false, bool between = false) {
    const double diag = diagonal(poses), step = longest_side(poses) / 32767;
    double worst = 0;
    const int64_t n = tl.frame_count(), sub = between ? 4 : 1;
    for (int64_t i = 0; i < (n - 1) * sub + 1; ++i) {
        double t = tl.key_times.front() + double(i) / double(sub) / tl.fps;
        double abs_sum = 0;
        std::vector<double> want = reference(poses, s, tl.key_times, t, z_up, &abs_sum);
        double e = max_error(d.evaluate(d.weights_at(double(float(t)))), want);
        EXPECT_LE(e, 0.5 * step * abs_sum + 2e-6 * diag) << scheme_name(s) << " t " << t;
        EXPECT_LE(e, 1e-3 * diag) << scheme_name(s) << " t " << t;
        if (e > 1e-3 * diag) break;
        worst = std::max(worst, e / diag);
    }
    return worst;
}

TEST(GltfCompress, EveryFrameOfEverySchemeIsWithinTheBound) {
    std::string dir = test::scratch_dir("gltf_compress_frames");
    PoseSet poses = figure_poses(11, 20000);
    double worst = 0;
    for (Scheme s : kAllSchemes) {
        std::string path = dir + "/" + scheme_name(s) + ".glb";
        Timeline tl = bake_gltf(poses, s, path, compressed());
        double e = check_frames(Decoded(path), poses, s, tl);
        std::printf("[ error    ] %-16s max error %.3g of the diagonal\n", scheme_name(s), e);
        worst = std::max(worst, e);
    }
    EXPECT_LT(worst, 1e-4);  // 16-bit-class positions: far inside the 1e-3 of the issue
}

TEST(GltfCompress, StructureFollowsTheExtensions) {
    std::string dir = test::scratch_dir("gltf_compress_structure");
    PoseSet poses = figure_poses(5, 3000);
    std::string path = dir + "/a.glb";
    bake_gltf(poses, Scheme::bezier2, path, compressed());
    Decoded d(path);
    const json& doc = d.doc;
    const std::vector<std::string> both = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
        std::vector<std::string> got = doc[list];
        std::sort(got.begin(), got.end());
        EXPECT_EQ(got, both) << list;
    }
    // Buffer 0: the BIN chunk, all of it compressed data; buffer 1: the fallback, no uri.
    ASSERT_EQ(doc["buffers"].size(), 2u);
    EXPECT_EQ(doc["buffers"][0]["byteLength"], d.buffers[0].size());
    EXPECT_FALSE(doc["buffers"][1].contains("uri"));
    EXPECT_EQ(doc["buffers"][1]["extensions"]["EXT_meshopt_compression"]["fallback"], true);
    size_t compressed_bytes = 0;
    for (const json& v : doc["bufferViews"]) {
        ASSERT_TRUE(v.contains("extensions")) << v.dump();
        const json& e = v["extensions"]["EXT_meshopt_compression"];
        EXPECT_EQ(v["buffer"], 1);
        EXPECT_EQ(e["buffer"], 0);
        EXPECT_EQ(size_t(v["byteOffset"]) % 4, 0u);
        EXPECT_LE(size_t(v["byteOffset"]) + size_t(v["byteLength"]),
                  size_t(doc["buffers"][1]["byteLength"]));
        EXPECT_EQ(size_t(e["count"]) * size_t(e["byteStride"]), size_t(v["byteLength"]));
        const size_t stride = e["byteStride"];
        const unsigned char header = (unsigned char)d.buffers[0][e["byteOffset"]];
        if (e["mode"] == "ATTRIBUTES") {
            EXPECT_EQ(stride % 4, 0u);
            EXPECT_LE(stride, 256u);
            EXPECT_EQ(header, 0xA0) << "vertex codec version 0";
        } else {
            EXPECT_EQ(e["mode"], "TRIANGLES");
            EXPECT_TRUE(stride == 2 || stride == 4);
            EXPECT_EQ(size_t(e["count"]) % 3, 0u);
            EXPECT_FALSE(e.contains("filter"));
            EXPECT_EQ(header, 0xE1) << "index codec version 1";
        }
        if (v.contains("byteStride")) {
            EXPECT_EQ(v["byteStride"], e["byteStride"]);
        }
        if (e.value("filter", "") == "OCTAHEDRAL") {
            EXPECT_TRUE(stride == 4 || stride == 8);
        }
        compressed_bytes += size_t(e["byteLength"]);
    }
    EXPECT_LE(compressed_bytes, d.buffers[0].size());

    const json& prim = d.primitive();
    const json& node = doc["nodes"][0];
    ASSERT_TRUE(node.contains("translation") && node.contains("scale"));
    EXPECT_EQ(node["scale"][0], node["scale"][1]);
    EXPECT_EQ(node["scale"][0], node["scale"][2]);
    // Positions: unsigned short grid coordinates, targets signed shorts on the same grid;
    // min/max are the integers stored.
    const json& pa = doc["accessors"][size_t(prim["attributes"]["POSITION"])];
    EXPECT_EQ(pa["componentType"], 5123);
    EXPECT_FALSE(pa.value("normalized", false));
    std::vector<int> positions = {prim["attributes"]["POSITION"].get<int>()};
    for (const json& t : prim["targets"]) {
        positions.push_back(t["POSITION"].get<int>());
        EXPECT_EQ(doc["accessors"][size_t(t["POSITION"])]["componentType"], 5122);
    }
    for (int a : positions) {
        const json& acc = doc["accessors"][size_t(a)];
        std::vector<double> v = d.read(a);
        for (size_t c = 0; c < 3; ++c) {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = c; i < v.size(); i += 3)
                lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
            EXPECT_EQ(acc["min"][c].get<double>(), lo) << "accessor " << a;
            EXPECT_EQ(acc["max"][c].get<double>(), hi) << "accessor " << a;
            EXPECT_EQ(std::floor(lo), lo);
        }
    }
    // Each keyframe is on the grid: base + target k within half a step of K_k.
    const double step = double(float(node["scale"][0]));
    for (size_t k = 0; k < poses.keyframe_count(); ++k) {
        std::vector<double> w(poses.keyframe_count() - 1, 0.0);
        if (k > 0) w[k - 1] = 1;
        std::vector<double> key(poses.positions[k].begin(), poses.positions[k].end());
        EXPECT_LE(max_error(d.evaluate(w), key), 0.5 * step * 1.0001) << "keyframe " << k;
    }
    // Normals: each keyframe's (base + delta, as a viewer sums them) close to the exact ones.
    std::vector<uint32_t> tris = triangulate(poses.positions[0].data(), poses.vertex_count(),
                                             poses.face_offsets, poses.face_indices);
    EXPECT_EQ(doc["accessors"][size_t(prim["attributes"]["NORMAL"])]["componentType"], 5122);
    for (size_t k = 0; k < poses.keyframe_count(); ++k) {
        std::vector<double> w(poses.keyframe_count() - 1, 0.0);
        if (k > 0) w[k - 1] = 1;
        std::vector<double> got = d.evaluate(w, "NORMAL");
        std::vector<float> want =
            vertex_normals(poses.positions[k].data(), poses.vertex_count(), tris);
        double worst = 0;
        for (size_t v = 0; v < poses.vertex_count(); ++v) {
            double dot = 0, len = 0;
            for (int c = 0; c < 3; ++c)
                dot += got[3 * v + c] * want[3 * v + c], len += got[3 * v + c] * got[3 * v + c];
            worst = std::max(worst, std::acos(std::min(1.0, dot / std::sqrt(len))));
        }
        std::printf("[ normals  ] keyframe %zu: worst %.4f rad\n", k, worst);
        EXPECT_LT(worst, 0.005) << "keyframe " << k << ": radians";
    }
    // Colours: bytes, within half a step of pose 0's.
    std::vector<double> col = d.read(prim["attributes"]["COLOR_0"]);
    for (size_t i = 0; i < col.size(); ++i) ASSERT_NEAR(col[i], poses.colors[0][i], 0.5 / 255);
    // Indices: the triangles, in order; the index codec may rotate a triangle's corners
    // (the winding stays).
    std::vector<double> idx = d.read(prim["indices"]);
    ASSERT_EQ(idx.size(), tris.size());
    for (size_t t = 0; t < idx.size(); t += 3) {
        int r = 0;
        while (r < 3 && idx[t + size_t(r)] != tris[t]) ++r;
        ASSERT_LT(r, 3) << "triangle " << t / 3;
        for (size_t c = 0; c < 3; ++c) ASSERT_EQ(idx[t + (size_t(r) + c) % 3], double(tris[t + c]));
    }
}

// The budget: at most 35% of the dense file of the same poses.
TEST(GltfCompress, AtMostAThirdOfTheDenseFile) {
    std::string dir = test::scratch_dir("gltf_compress_size");
    PoseSet poses = figure_poses(11, 20000);
    GltfOptions dense;
    dense.sparse = GltfOptions::Sparse::off;
    bake_gltf(poses, Scheme::bezier2, dir + "/dense.glb", dense);
    bake_gltf(poses, Scheme::bezier2, dir + "/small.glb", compressed());
    const size_t a = fs::file_size(dir + "/dense.glb"), b = fs::file_size(dir + "/small.glb");
    std::printf(
        "[ size     ] %zu vertices, %zu poses: dense .glb %zu bytes, --compress %zu (%.1f%%)\n",
        poses.vertex_count(), poses.keyframe_count(), a, b, 100.0 * double(b) / double(a));
    EXPECT_LE(double(b), 0.35 * double(a));
}

TEST(GltfCompress, GltfExactCurvesAndZUp) {
    std::string dir = test::scratch_dir("gltf_compress_variants");
    PoseSet poses = figure_poses(6, 2000);
    // .gltf: buffer 0 is the .bin, with nothing but compressed data in it.
    Timeline tl = bake_gltf(poses, Scheme::catmull_rom, dir + "/a.gltf", compressed());
    EXPECT_EQ(std::vector<std::string>({"a.bin", "a.gltf"}), [&] {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }());
    Decoded text(dir + "/a.gltf");
    EXPECT_EQ(text.doc["buffers"][0]["uri"], "a.bin");
    EXPECT_EQ(text.doc["buffers"][0]["byteLength"], fs::file_size(dir + "/a.bin"));
    check_frames(text, poses, Scheme::catmull_rom, tl);
    // --gltf-curve exact: exact between frames too, up to the quantization.
    GltfOptions exact;
    exact.curve = GltfOptions::Curve::exact;
    for (Scheme s : {Scheme::bezier2, Scheme::catmull_rom, Scheme::bspline}) {
        std::string path = dir + "/exact_" + scheme_name(s) + ".glb";
        Timeline t = bake_gltf(poses, s, path, compressed(exact));
        Decoded d(path);
        EXPECT_EQ(d.doc["animations"][0]["samplers"][0]["interpolation"], "CUBICSPLINE");
        check_frames(d, poses, s, t, false, true);
    }
    // --up z: rotated in the data; the grid is over the rotated positions.
    PoseSet zup = figure_poses(5, 2000, false, true);
    GltfOptions up;
    up.z_up = true;
    Timeline t = bake_gltf(zup, Scheme::bezier2, dir + "/z.glb", compressed(up));
    Decoded z(dir + "/z.glb");
    EXPECT_FALSE(z.primitive()["attributes"].contains("COLOR_0"));
    check_frames(z, zup, Scheme::bezier2, t, true);
    std::vector<double> rest = z.evaluate(std::vector<double>(4, 0.0));
    double lo = INFINITY, hi = -INFINITY;
    for (size_t v = 0; v < zup.vertex_count(); ++v)
        lo = std::min(lo, rest[3 * v + 1]), hi = std::max(hi, rest[3 * v + 1]);
    EXPECT_NEAR(hi - lo, 1.8, 0.15) << "stands up along +Y";
    // A single frame: one STEP key.
    bake_gltf(poses, Scheme::bezier2, dir + "/one.glb", compressed(), {3, 4});
    Decoded one(dir + "/one.glb");
    EXPECT_EQ(one.doc["animations"][0]["samplers"][0]["interpolation"], "STEP");
    EXPECT_LE(max_error(one.evaluate(one.weights_at(0)),
                        reference(poses, Scheme::bezier2, tl.key_times, tl.frame_time(3))),
              1e-4 * diagonal(poses));
}

TEST(GltfCompress, SparseIsIgnoredAndLargeMeshesUseIntIndices) {
    std::string dir = test::scratch_dir("gltf_compress_sparse");
    PoseSet poses = figure_poses(3, 80000);  // more than 65535 vertices
    ASSERT_GT(poses.vertex_count(), 65535u);
    GltfOptions on;
    on.sparse = GltfOptions::Sparse::on;
    std::vector<std::string> notes;
    Timeline tl = bake_gltf(poses, Scheme::linear, dir + "/big.glb", compressed(on), {}, &notes);
    ASSERT_EQ(notes.size(), 2u);  // which readers take the file, then --sparse on
    EXPECT_EQ(notes[0].rfind(dir + "/big.glb: written with EXT_meshopt_compression", 0), 0u)
        << notes[0];
    EXPECT_NE(notes[0].find("Blender's importer (3.4 through 5.1) does not"), std::string::npos)
        << notes[0];
    EXPECT_NE(notes[1].find("--sparse on does not apply"), std::string::npos) << notes[1];
    Decoded d(dir + "/big.glb");  // read() fails on sparse accessors
    EXPECT_EQ(d.doc["accessors"][size_t(d.primitive()["indices"])]["componentType"], 5125);
    check_frames(d, poses, Scheme::linear, tl);
}

TEST(GltfCompress, PassesTheKhronosValidator) {
    const char* script = std::getenv("KEYBAKE_GLTF_VALIDATOR");
    if (!script || !*script)
        GTEST_SKIP() << "KEYBAKE_GLTF_VALIDATOR is not set (path of scripts/validate-gltf.sh)";
    std::string dir = test::scratch_dir("gltf_compress_validator");
    std::vector<std::string> files;
    PoseSet figure = figure_poses(11, 3000);
    PoseSet zup = figure_poses(5, 2000, false, true);
    GltfOptions exact, up;
    exact.curve = GltfOptions::Curve::exact;
    up.z_up = true;
    auto add = [&](const PoseSet& poses, Scheme s, const std::string& name, GltfOptions o,
                   FrameRange range = {}) {
        bake_gltf(poses, s, dir + "/" + name, compressed(o), range);
        files.push_back(dir + "/" + name);
    };
    for (Scheme s : kAllSchemes) add(figure, s, std::string("c_") + scheme_name(s) + ".glb", {});
    add(figure, Scheme::bspline, "exact.glb", exact);
    add(figure, Scheme::catmull_rom, "text.gltf", {});
    add(zup, Scheme::bezier2, "zup.glb", up);
    add(figure, Scheme::bezier2, "one_frame.glb", {}, {3, 4});
    std::string cmd = "'";
    cmd += script;
    cmd += '\'';
    for (const auto& f : files) cmd += " '" + f + "'";
    cmd += " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_TRUE(p);
    std::string report;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) report.append(buf, n);
    int status = pclose(p);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << report;
    // The only remarks allowed (infos): the validator does not know EXT_meshopt_compression,
    // so it cannot see that the views read buffer 0.
    std::istringstream lines(report);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("  ", 0) == 0) {
            EXPECT_TRUE(line.rfind("  Info: UNSUPPORTED_EXTENSION /extensionsUsed/", 0) == 0 ||
                        line.rfind("  Info: UNUSED_OBJECT /buffers/0:", 0) == 0)
                << line;
        }
    std::printf("%s", report.c_str());
}

}  // namespace
}  // namespace kb

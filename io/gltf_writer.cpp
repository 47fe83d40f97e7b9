#include "io/gltf_writer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>

#include "core/error.h"
#include "core/normals.h"
#include "core/scheme_curves.h"
#include "core/triangulate.h"
#include "io/atomic_file.h"
#include "io/gltf_compress.h"
#include "io/gltf_json.h"

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian");

namespace kb {

std::string gltf_buffer_path(const std::string& gltf_path) {
    return std::filesystem::path(gltf_path).replace_extension(".bin").string();
}

namespace {

constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr size_t kBlock = 16384;         // vertices per write
constexpr size_t kManyTargets = 64;      // engines commonly stop around here
constexpr size_t kMaxGlb = 0xFFFFFFFFu;  // GLB lengths are uint32
constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr const char* kQuantization = "KHR_mesh_quantization";

size_t align4(size_t n) {
    return (n + 3) & ~size_t(3);
}

// Counts what a view writes, so a wrong planned length is caught before the file is final.
struct ViewOut {
    AtomicFile& file;
    size_t written = 0;
    void write(const void* data, size_t size) {
        file.write(data, size);
        written += size;
    }
};

struct View {
    size_t offset = 0, length = 0;  // in its buffer
    int buffer = 0;                 // 1: the meshopt fallback buffer, which has no data
    int target = 0, stride = 0;
    std::function<void(ViewOut&)> write;  // writes the view's bytes of buffer 0
    // Set: the view's data is this encoding, at meshopt_offset in buffer 0.
    std::shared_ptr<const MeshoptView> meshopt;
    size_t meshopt_offset = 0;
    size_t stored_offset() const { return meshopt ? meshopt_offset : offset; }
    size_t stored_length() const { return meshopt ? meshopt->data.size() : length; }
};

struct SparsePart {
    size_t count = 0;
    int index_type = kUnsignedInt;
    int indices_view = -1, values_view = -1;
};

struct Accessor {
    int view = -1;  // -1: all zeros (or sparse)
    int component = kFloat;
    bool normalized = false;
    size_t count = 0;
    const char* type = "SCALAR";
    std::vector<double> min, max;
    std::optional<SparsePart> sparse;
};

// A per-vertex vec3 attribute as stored: rotate(a[v]) - rotate(b[v]) (b null: rotate(a[v])).
struct Vec3Source {
    const float* a = nullptr;
    const float* b = nullptr;
};

int index_type_for(uint64_t max_index, bool restart_free) {
    // Triangle indices must not use the type's largest value (primitive restart).
    uint64_t r = restart_free ? 1 : 0;
    if (max_index + r <= 0xFF) return kUnsignedByte;
    if (max_index + r <= 0xFFFF) return kUnsignedShort;
    return kUnsignedInt;
}

size_t component_size(int type) {
    return type == kUnsignedByte ? 1 : type == kUnsignedShort ? 2 : 4;
}

// Writes integers of one component type from a generator, in blocks.
template <typename Gen>
void write_indices(ViewOut& out, int type, size_t count, Gen next) {
    std::vector<unsigned char> buf;
    const size_t size = component_size(type);
    buf.reserve(kBlock * size);
    for (size_t i = 0; i < count; ++i) {
        uint32_t v = next();
        unsigned char bytes[4];
        std::memcpy(bytes, &v, 4);
        buf.insert(buf.end(), bytes, bytes + size);
        if (buf.size() >= kBlock * size) {
            out.write(buf.data(), buf.size());
            buf.clear();
        }
    }
    out.write(buf.data(), buf.size());
}

class GltfWriter final : public FrameSink {
public:
    GltfWriter(std::string path, const GltfOptions& options, std::vector<std::string>* notes)
        : path_(std::move(path)), options_(options), notes_(notes) {}

    bool needs_positions() const override { return false; }

    void begin(const BakeContext& context) override {
        poses_ = &context.poses;
        const PoseSet& poses = context.poses;
        const std::string& source = poses.names.empty() ? path_ : poses.names[0];
        if (poses.face_count() == 0)
            throw InputError(source + ": glTF output needs faces; the poses are a point cloud");
        const size_t m = poses.vertex_count();
        for (size_t k = 0; k < poses.keyframe_count(); ++k)
            for (size_t i = 0; i < 3 * m; ++i)
                if (!std::isfinite(poses.positions[k][i]))
                    throw InputError(name_of(k) + ": vertex " + std::to_string(i / 3) +
                                     " has a non-finite coordinate");
        triangles_ =
            triangulate(poses.positions[0].data(), m, poses.face_offsets, poses.face_indices);
        if (triangles_.empty())
            throw InputError(source + ": glTF output needs faces; no face has 3 distinct vertices");
        normals_.clear();
        for (const auto& key : poses.positions)
            normals_.push_back(vertex_normals(key.data(), m, triangles_));

        key_times_ = context.timeline.key_times;
        const size_t targets = target_count();
        curves_.reset();
        if (options_.curve == GltfOptions::Curve::exact) {
            curves_ = scheme_weight_polynomials(context.scheme, key_times_);
            if (!curves_)
                note(path_ + ": --gltf-curve exact: the " + scheme_name(context.scheme) +
                     " scheme over " + std::to_string(poses.keyframe_count()) +
                     " keyframes has degree " +
                     std::to_string(scheme_degree(context.scheme, poses.keyframe_count())) +
                     ", more than glTF's cubic splines can hold; wrote sampled LINEAR keys");
        }
        if (options_.compress && options_.sparse == GltfOptions::Sparse::on)
            note(path_ +
                 ": --sparse on does not apply with --compress; the targets are dense "
                 "(meshopt packs their zero deltas to almost nothing)");
        if (targets > kManyTargets)
            note(path_ + ": " + std::to_string(targets) +
                 " morph targets; many engines and viewers load at most " +
                 std::to_string(kManyTargets) + " (use fewer keyframes)");
        for (size_t k = 1; k < poses.colors.size(); ++k)
            if (poses.colors[k] != poses.colors[0]) {
                note(path_ + ": vertex colours change between poses; glTF morph targets do " +
                     "not carry colour portably, so the file has pose 0's colours");
                break;
            }
        times_.clear();
        weights_.clear();
        times_.reserve(size_t(context.range.count()));
        if (!curves_) weights_.reserve(size_t(context.range.count()) * targets);
    }

    void write_frame(const Frame& frame) override {
        times_.push_back(frame.time);
        if (curves_) return;  // the keys come from the polynomials
        const size_t targets = target_count();
        size_t at = weights_.size();
        weights_.resize(at + targets, 0.0f);
        for (const KeyWeight& w : frame.weights)
            if (w.key >= 1 && w.key <= targets) weights_[at + w.key - 1] = float(w.weight);
    }

    void finish() override {
        plan();
        std::string json = make_json();
        if (options_.binary) {
            while (json.size() % 4) json += ' ';
            const size_t total = 12 + 8 + json.size() + 8 + buffer_length_;
            if (total > kMaxGlb)
                throw OutputError(path_ + ": " + std::to_string(total) +
                                  " bytes is over the 4 GiB limit of .glb; write .gltf");
            AtomicFile file(path_);
            const uint32_t header[5] = {0x46546C67, 2, uint32_t(total), uint32_t(json.size()),
                                        0x4E4F534A};
            file.write(header, sizeof header);
            file.write(json);
            const uint32_t bin[2] = {uint32_t(buffer_length_), 0x004E4942};
            file.write(bin, sizeof bin);
            write_buffer(file);
            file.commit();
            outputs_ = {path_};
        } else {
            const std::string bin_path = gltf_buffer_path(path_);
            AtomicFile bin(bin_path);
            write_buffer(bin);
            AtomicFile file(path_);
            file.write(json);
            bin.commit();
            file.commit();
            outputs_ = {path_, bin_path};
        }
    }

    std::vector<std::string> outputs() const override { return outputs_; }

private:
    size_t target_count() const {
        return poses_->keyframe_count() > 0 ? poses_->keyframe_count() - 1 : 0;
    }
    std::string name_of(size_t k) const {
        return k < poses_->names.size() ? poses_->names[k] : "pose " + std::to_string(k);
    }
    void note(std::string s) {
        if (notes_) notes_->push_back(std::move(s));
    }

    void store(const float* in, float* out) const {
        if (options_.z_up) {
            out[0] = in[0], out[1] = in[2], out[2] = -in[1];
        } else {
            out[0] = in[0], out[1] = in[1], out[2] = in[2];
        }
    }
    // The stored value of vertex v; true when it is not exactly (0, 0, 0).
    bool vec3(const Vec3Source& s, size_t v, float* out) const {
        store(s.a + 3 * v, out);
        if (s.b) {
            float b[3];
            store(s.b + 3 * v, b);
            for (int c = 0; c < 3; ++c) out[c] -= b[c];
        }
        return out[0] != 0 || out[1] != 0 || out[2] != 0;
    }

    int add_view(size_t length, int target, int stride, std::function<void(ViewOut&)> write) {
        View v;
        v.offset = buffer_length_;
        v.length = length;
        v.target = target;
        v.stride = stride;
        v.write = std::move(write);
        buffer_length_ = align4(buffer_length_ + length);
        views_.push_back(std::move(v));
        return int(views_.size() - 1);
    }
    // A view of the fallback buffer whose data is `encoded`, stored in buffer 0.
    int add_meshopt_view(MeshoptView encoded, int target, int stride) {
        View v;
        v.buffer = 1;
        v.offset = fallback_length_;
        v.length = encoded.count * encoded.stride;
        v.target = target;
        v.stride = stride;
        fallback_length_ = align4(fallback_length_ + v.length);
        auto shared = std::make_shared<const MeshoptView>(std::move(encoded));
        v.meshopt_offset = buffer_length_;
        buffer_length_ = align4(buffer_length_ + shared->data.size());
        v.write = [shared](ViewOut& out) { out.write(shared->data.data(), shared->data.size()); };
        v.meshopt = std::move(shared);
        views_.push_back(std::move(v));
        return int(views_.size() - 1);
    }
    int add_accessor(Accessor a) {
        accessors_.push_back(std::move(a));
        return int(accessors_.size() - 1);
    }

    int add_triangle_indices() {
        uint32_t max_index = *std::max_element(triangles_.begin(), triangles_.end());
        Accessor a;
        a.component = index_type_for(max_index, true);
        a.count = triangles_.size();
        a.view = add_view(a.count * component_size(a.component), kElementArrayBuffer, 0,
                          [this, type = a.component](ViewOut& out) {
                              size_t i = 0;
                              write_indices(out, type, triangles_.size(),
                                            [&] { return triangles_[i++]; });
                          });
        return add_accessor(std::move(a));
    }

    // A vec3 float attribute of every vertex: dense, or for a morph target (s.b set) sparse
    // over the vertices whose stored delta is not exactly zero, as the options say.
    int add_vec3(Vec3Source s, bool bounds) {
        const size_t m = poses_->vertex_count();
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        size_t moving = 0;
        size_t last = 0;
        for (size_t v = 0; v < m; ++v) {
            float x[3];
            if (vec3(s, v, x)) ++moving, last = v;
            for (int c = 0; c < 3; ++c)
                lo[c] = std::min(lo[c], x[c]), hi[c] = std::max(hi[c], x[c]);
        }
        Accessor a;
        a.count = m;
        a.type = "VEC3";
        if (bounds) {
            a.min.assign(lo, lo + 3);
            a.max.assign(hi, hi + 3);
        }
        const size_t dense = 12 * m;
        bool sparse = false;
        int index_type = index_type_for(last, false);
        if (s.b && options_.sparse != GltfOptions::Sparse::off) {
            size_t bytes = align4(moving * component_size(index_type)) + 12 * moving;
            sparse = options_.sparse == GltfOptions::Sparse::on || bytes < dense;
        }
        if (!sparse) {
            a.view = add_view(dense, kArrayBuffer, 12, [this, s, m](ViewOut& out) {
                std::vector<float> buf(3 * kBlock);
                for (size_t v0 = 0; v0 < m; v0 += kBlock) {
                    size_t n = std::min(kBlock, m - v0);
                    for (size_t i = 0; i < n; ++i) vec3(s, v0 + i, &buf[3 * i]);
                    out.write(buf.data(), 12 * n);
                }
            });
        } else if (moving > 0) {  // moving == 0: no view, no sparse: all zeros
            SparsePart p;
            p.count = moving;
            p.index_type = index_type;
            p.indices_view = add_view(moving * component_size(index_type), 0, 0,
                                      [this, s, moving, index_type](ViewOut& out) {
                                          size_t v = 0;
                                          float x[3];
                                          write_indices(out, index_type, moving, [&] {
                                              while (!vec3(s, v, x)) ++v;
                                              return uint32_t(v++);
                                          });
                                      });
            p.values_view = add_view(12 * moving, 0, 0, [this, s, m](ViewOut& out) {
                std::vector<float> buf;
                buf.reserve(3 * kBlock);
                float x[3];
                for (size_t v = 0; v < m; ++v) {
                    if (!vec3(s, v, x)) continue;
                    buf.insert(buf.end(), x, x + 3);
                    if (buf.size() >= 3 * kBlock) {
                        out.write(buf.data(), 4 * buf.size());
                        buf.clear();
                    }
                }
                out.write(buf.data(), 4 * buf.size());
            });
            a.sparse = p;
        }
        return add_accessor(std::move(a));
    }

    // Pose 0's colours: normalized unsigned bytes when they are 8-bit values (lossless),
    // else normalized unsigned shorts.
    int add_colors() {
        const std::vector<float>& c = poses_->colors[0];
        bool bytes = std::all_of(c.begin(), c.end(), [](float x) {
            double s = double(x) * 255.0;
            return std::fabs(s - std::round(s)) < 1e-3;
        });
        Accessor a;
        a.component = bytes ? kUnsignedByte : kUnsignedShort;
        a.normalized = true;
        a.count = poses_->vertex_count();
        a.type = "VEC4";
        const size_t size = component_size(a.component);
        a.view = add_view(4 * size * a.count, kArrayBuffer, int(4 * size),
                          [this, type = a.component](ViewOut& out) {
                              const std::vector<float>& col = poses_->colors[0];
                              const double scale = type == kUnsignedByte ? 255.0 : 65535.0;
                              size_t i = 0;
                              write_indices(out, type, col.size(), [&] {
                                  double x = std::clamp(double(col[i++]), 0.0, 1.0);
                                  return uint32_t(std::lround(x * scale));
                              });
                          });
        return add_accessor(std::move(a));
    }

    // Scalars; `row` of them make one element for the meshopt codec when compressing (it
    // predicts each byte from the same byte of the previous element).
    int add_floats(std::vector<float> data, bool bounds, size_t row = 1) {
        Accessor a;
        a.count = data.size();
        if (bounds && !data.empty()) {
            a.min = {*std::min_element(data.begin(), data.end())};
            a.max = {*std::max_element(data.begin(), data.end())};
        }
        if (options_.compress) {
            const size_t stride = 4 * row <= 256 && data.size() % row == 0 ? 4 * row : 4;
            a.view = add_meshopt_view(meshopt_encode(data.data(), 4 * data.size() / stride, stride,
                                                     MeshoptMode::attributes),
                                      0, 0);
            return add_accessor(std::move(a));
        }
        auto shared = std::make_shared<std::vector<float>>(std::move(data));
        a.view = add_view(4 * shared->size(), 0, 0, [shared](ViewOut& out) {
            out.write(shared->data(), 4 * shared->size());
        });
        return add_accessor(std::move(a));
    }

    std::vector<float> key_times_as_float(const std::vector<double>& times) const {
        std::vector<float> out(times.begin(), times.end());
        for (size_t i = 1; i < out.size(); ++i)
            if (!(out[i] > out[i - 1]))
                throw InputError(path_ + ": frame times " + std::to_string(times[i - 1]) + " and " +
                                 std::to_string(times[i]) +
                                 " are the same in float32; glTF needs increasing times "
                                 "(lower --fps)");
        return out;
    }

    int add_compressed(CompressedAccessor c, int target) {
        Accessor a;
        a.component = c.component;
        a.normalized = c.normalized;
        a.count = c.count;
        a.type = c.type;
        a.min = std::move(c.min);
        a.max = std::move(c.max);
        const int stride = target == kArrayBuffer ? int(c.view.stride) : 0;
        a.view = add_meshopt_view(std::move(c.view), target, stride);
        return add_accessor(std::move(a));
    }

    // --compress: the mesh quantized (KHR_mesh_quantization) and meshopt-encoded
    // (EXT_meshopt_compression), never sparse; see io/gltf_compress.h.
    void plan_compressed_mesh() {
        const PoseSet& poses = *poses_;
        const size_t m = poses.vertex_count();
        auto stored = [&](const std::vector<float>& key) {
            std::vector<float> out(3 * m);
            for (size_t v = 0; v < m; ++v) store(&key[3 * v], &out[3 * v]);
            return out;
        };
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (const auto& key : poses.positions)
            for (size_t v = 0; v < m; ++v) {
                float x[3];
                store(&key[3 * v], x);
                for (int c = 0; c < 3; ++c)
                    lo[c] = std::min(lo[c], x[c]), hi[c] = std::max(hi[c], x[c]);
            }
        grid_ = position_grid(lo, hi);
        const MeshCompressor mesh(*grid_, stored(poses.positions[0]).data(),
                                  stored(normals_[0]).data(), m);
        position_ = add_compressed(mesh.positions(), kArrayBuffer);
        normal_ = add_compressed(mesh.normals(), kArrayBuffer);
        color_ = poses.has_colors()
                     ? add_compressed(MeshCompressor::colors(poses.colors[0]), kArrayBuffer)
                     : -1;
        target_accessors_.clear();
        for (size_t k = 1; k < poses.keyframe_count(); ++k) {
            int p = add_compressed(mesh.position_deltas(stored(poses.positions[k]).data()),
                                   kArrayBuffer);
            int n = add_compressed(mesh.normal_deltas(stored(normals_[k]).data()), kArrayBuffer);
            target_accessors_.push_back({p, n});
        }
        indices_ = add_compressed(MeshCompressor::triangles(triangles_), kElementArrayBuffer);
    }

    // Lays out every accessor and buffer view (nothing is written yet).
    void plan() {
        views_.clear();
        accessors_.clear();
        buffer_length_ = fallback_length_ = 0;
        grid_.reset();
        if (options_.compress)
            plan_compressed_mesh();
        else
            plan_mesh();
        plan_animation();
    }

    void plan_mesh() {
        const PoseSet& poses = *poses_;
        position_ = add_vec3({poses.positions[0].data(), nullptr}, true);
        normal_ = add_vec3({normals_[0].data(), nullptr}, false);
        color_ = poses.has_colors() ? add_colors() : -1;
        target_accessors_.clear();
        for (size_t k = 1; k < poses.keyframe_count(); ++k) {
            int p = add_vec3({poses.positions[k].data(), poses.positions[0].data()}, true);
            int n = add_vec3({normals_[k].data(), normals_[0].data()}, false);
            target_accessors_.push_back({p, n});
        }
        indices_ = add_triangle_indices();
    }

    void plan_animation() {
        input_ = output_ = -1;
        const size_t targets = target_count();
        if (times_.empty() || targets == 0) return;
        if (curves_) {
            CubicSplineKeys keys = cubic_spline_keys(*curves_, times_.front(), times_.back());
            const size_t n = keys.times.size(), p = keys.keyframes;
            std::vector<float> out;
            out.reserve(3 * n * targets);
            for (size_t i = 0; i < n; ++i) {
                for (size_t k = 1; k < p; ++k) out.push_back(float(keys.in_tangents[i * p + k]));
                for (size_t k = 1; k < p; ++k) out.push_back(float(keys.values[i * p + k]));
                for (size_t k = 1; k < p; ++k) out.push_back(float(keys.out_tangents[i * p + k]));
            }
            if (n == 1) out = std::vector<float>(out.begin() + targets, out.begin() + 2 * targets);
            interpolation_ = n == 1 ? "STEP" : "CUBICSPLINE";
            input_ = add_floats(key_times_as_float(keys.times), true);
            output_ = add_floats(std::move(out), false, targets);
        } else {
            interpolation_ = times_.size() == 1 ? "STEP" : "LINEAR";
            input_ = add_floats(key_times_as_float(times_), true);
            output_ = add_floats(std::move(weights_), false, targets);
        }
    }

    std::string target_name(size_t k, const std::vector<std::string>& taken) const {
        std::string stem = valid_utf8(std::filesystem::path(name_of(k)).stem().string());
        if (stem.empty()) stem = "pose_" + std::to_string(k);
        std::string name = stem;
        for (int n = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++n)
            name = stem + "_" + std::to_string(n);
        return name;
    }

    std::string make_json() const {
        const PoseSet& poses = *poses_;
        const std::string name = valid_utf8(std::filesystem::path(path_).stem().string());
        Json j;
        j.begin_object();
        j.key("asset").begin_object();
        j.field("generator", "keybake " KEYBAKE_VERSION).field("version", "2.0");
        j.end_object();
        if (options_.compress)
            for (const char* list : {"extensionsUsed", "extensionsRequired"})
                j.key(list).begin_array().value(kMeshopt).value(kQuantization).end_array();
        j.field("scene", 0);
        j.key("scenes").begin_array().begin_object();
        j.key("nodes").begin_array().value(0).end_array();
        j.end_object().end_array();
        j.key("nodes").begin_array().begin_object();
        j.field("name", name).field("mesh", 0);
        if (grid_) {  // grid coordinates -> positions
            j.key("translation").begin_array();
            for (float o : grid_->offset) j.number(o);
            j.end_array().key("scale").begin_array();
            for (int c = 0; c < 3; ++c) j.number(grid_->scale);
            j.end_array();
        }
        j.end_object().end_array();

        j.key("meshes").begin_array().begin_object();
        j.field("name", name);
        j.key("primitives").begin_array().begin_object();
        j.key("attributes").begin_object();
        j.field("POSITION", position_).field("NORMAL", normal_);
        if (color_ >= 0) j.field("COLOR_0", color_);
        j.end_object();
        j.field("indices", indices_).field("material", 0);
        if (!target_accessors_.empty()) {
            j.key("targets").begin_array();
            for (auto [p, n] : target_accessors_)
                j.begin_object().field("POSITION", p).field("NORMAL", n).end_object();
            j.end_array();
        }
        j.end_object().end_array();  // primitives
        if (!target_accessors_.empty()) {
            j.key("weights").begin_array();
            for (size_t k = 0; k < target_accessors_.size(); ++k) j.value(0);
            j.end_array();
            j.key("extras").begin_object().key("targetNames").begin_array();
            std::vector<std::string> taken;
            for (size_t k = 1; k < poses.keyframe_count(); ++k) {
                taken.push_back(target_name(k, taken));
                j.value(taken.back());
            }
            j.end_array().end_object();
        }
        j.end_object().end_array();  // meshes

        // Clay when there are no vertex colours; white so COLOR_0 shows as it is otherwise.
        double base = color_ >= 0 ? 1.0 : 0.8;
        j.key("materials").begin_array().begin_object();
        j.field("name", "keybake");
        j.key("pbrMetallicRoughness").begin_object();
        j.key("baseColorFactor").begin_array().number(base).number(base).number(base).number(1);
        j.end_array();
        j.key("metallicFactor").number(0).key("roughnessFactor").number(0.8);
        j.end_object();
        j.field("doubleSided", true);
        j.end_object().end_array();

        if (input_ >= 0) {
            j.key("animations").begin_array().begin_object();
            j.field("name", "bake");
            j.key("channels").begin_array().begin_object();
            j.field("sampler", 0);
            j.key("target").begin_object().field("node", 0).field("path", "weights").end_object();
            j.end_object().end_array();
            j.key("samplers").begin_array().begin_object();
            j.field("input", input_).field("interpolation", interpolation_);
            j.field("output", output_);
            j.end_object().end_array();
            j.end_object().end_array();
        }

        j.key("accessors").begin_array();
        for (const Accessor& a : accessors_) {
            j.begin_object();
            if (a.view >= 0) j.field("bufferView", a.view);
            j.field("componentType", a.component);
            if (a.normalized) j.field("normalized", true);
            j.field("count", uint64_t(a.count)).field("type", a.type);
            if (!a.min.empty()) {
                j.key("min").begin_array();
                for (double v : a.min) j.number(v);
                j.end_array().key("max").begin_array();
                for (double v : a.max) j.number(v);
                j.end_array();
            }
            if (a.sparse) {
                j.key("sparse").begin_object().field("count", uint64_t(a.sparse->count));
                j.key("indices").begin_object();
                j.field("bufferView", a.sparse->indices_view);
                j.field("componentType", a.sparse->index_type).end_object();
                j.key("values").begin_object().field("bufferView", a.sparse->values_view);
                j.end_object().end_object();
            }
            j.end_object();
        }
        j.end_array();

        j.key("bufferViews").begin_array();
        for (const View& v : views_) {
            j.begin_object().field("buffer", v.buffer);
            j.field("byteOffset", uint64_t(v.offset)).field("byteLength", uint64_t(v.length));
            if (v.stride) j.field("byteStride", v.stride);
            if (v.target) j.field("target", v.target);
            if (v.meshopt) {
                const MeshoptView& e = *v.meshopt;
                j.key("extensions").begin_object().key(kMeshopt).begin_object();
                j.field("buffer", 0).field("byteOffset", uint64_t(v.meshopt_offset));
                j.field("byteLength", uint64_t(e.data.size()));
                j.field("byteStride", uint64_t(e.stride)).field("count", uint64_t(e.count));
                j.field("mode", meshopt_mode_name(e.mode));
                if (e.filter != MeshoptFilter::none)
                    j.field("filter", meshopt_filter_name(e.filter));
                j.end_object().end_object();
            }
            j.end_object();
        }
        j.end_array();

        j.key("buffers").begin_array().begin_object();
        j.field("byteLength", uint64_t(buffer_length_));
        if (!options_.binary) {
            std::string bin = std::filesystem::path(gltf_buffer_path(path_)).filename().string();
            j.field("uri", uri_escape(bin));
        }
        j.end_object();
        if (options_.compress) {  // what the views decode into; a viewer allocates it
            j.begin_object().field("byteLength", uint64_t(fallback_length_));
            j.key("extensions").begin_object().key(kMeshopt).begin_object();
            j.field("fallback", true).end_object().end_object();
            j.end_object();
        }
        j.end_array();
        j.end_object();
        return j.take();
    }

    void write_buffer(AtomicFile& file) const {
        static const char zeros[4] = {0, 0, 0, 0};
        size_t at = 0;
        for (const View& v : views_) {
            file.write(zeros, v.stored_offset() - at);
            ViewOut out{file};
            v.write(out);
            if (out.written != v.stored_length())
                throw std::logic_error("glTF writer: view planned as " +
                                       std::to_string(v.stored_length()) + " bytes wrote " +
                                       std::to_string(out.written));
            at = v.stored_offset() + v.stored_length();
        }
        file.write(zeros, buffer_length_ - at);
    }

    std::string path_;
    GltfOptions options_;
    std::vector<std::string>* notes_;

    const PoseSet* poses_ = nullptr;
    std::vector<double> key_times_;
    std::vector<uint32_t> triangles_;
    std::vector<std::vector<float>> normals_;  // per keyframe, in the poses' axes
    std::optional<WeightPolynomials> curves_;  // set: exact CUBICSPLINE keys
    std::vector<double> times_;                // baked frame times
    std::vector<float> weights_;               // w_1 ... w_p-1 per frame (sampled)

    std::vector<View> views_;
    std::vector<Accessor> accessors_;
    size_t buffer_length_ = 0;          // buffer 0 (the .glb's BIN chunk, the .bin)
    size_t fallback_length_ = 0;        // buffer 1, --compress only
    std::optional<PositionGrid> grid_;  // --compress: the node's transform
    int position_ = -1, normal_ = -1, color_ = -1, indices_ = -1, input_ = -1, output_ = -1;
    std::vector<std::pair<int, int>> target_accessors_;  // POSITION, NORMAL per target
    const char* interpolation_ = "LINEAR";
    std::vector<std::string> outputs_;
};

}  // namespace

std::unique_ptr<FrameSink> make_gltf_writer(const std::string& path, const GltfOptions& options,
                                            std::vector<std::string>* notes) {
    return std::make_unique<GltfWriter>(path, options, notes);
}

}  // namespace kb

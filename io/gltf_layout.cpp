#include "io/gltf_layout.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/error.h"

namespace kb::gltf {

namespace {

constexpr size_t kBlock = 16384;  // vertices per write

int index_type_for(uint64_t max_index, bool restart_free) {
    // Triangle indices must not use the type's largest value (primitive restart).
    uint64_t r = restart_free ? 1 : 0;
    if (max_index + r <= 0xFF) return kUnsignedByte;
    if (max_index + r <= 0xFFFF) return kUnsignedShort;
    return kUnsignedInt;
}

// Writes `count` values of T from a generator, in blocks.
template <typename T, typename Gen>
void write_values(ViewOut& out, size_t count, Gen& next) {
    std::vector<T> buf(std::min(count, kBlock));
    for (size_t i = 0; i < count; i += buf.size()) {
        const size_t n = std::min(buf.size(), count - i);
        for (size_t j = 0; j < n; ++j) buf[j] = T(next());
        out.write(buf.data(), n * sizeof(T));
    }
}

// Writes integers of one component type (each fits it) from a generator, in blocks,
// little-endian as glTF has them (on a little-endian host, as keybake's binary writers are).
template <typename Gen>
void write_indices(ViewOut& out, int type, size_t count, Gen next) {
    static_assert(std::endian::native == std::endian::little);
    if (type == kUnsignedByte)
        write_values<uint8_t>(out, count, next);
    else if (type == kUnsignedShort)
        write_values<uint16_t>(out, count, next);
    else
        write_values<uint32_t>(out, count, next);
}

// A position or normal in glTF's axes: (x, y, z) -> (x, z, -y) when the poses are Z-up.
void store(const float* in, float* out, bool z_up) {
    if (z_up) {
        out[0] = in[0], out[1] = in[2], out[2] = -in[1];
    } else {
        out[0] = in[0], out[1] = in[1], out[2] = in[2];
    }
}

// #V by 3 values of one keyframe as stored.
std::vector<float> stored(std::span<const float> key, size_t m, bool z_up) {
    std::vector<float> out(3 * m);
    for (size_t v = 0; v < m; ++v) store(&key[3 * v], &out[3 * v], z_up);
    return out;
}

// A per-vertex vec3 attribute as stored: rotate(a[v]) - rotate(b[v]) (b null: rotate(a[v])).
struct Vec3Source {
    const float* a = nullptr;
    const float* b = nullptr;
    bool z_up = false;
    // The stored value of vertex v; true when it is not exactly (0, 0, 0).
    bool at(size_t v, float* out) const {
        store(a + 3 * v, out, z_up);
        if (b) {
            float sb[3];
            store(b + 3 * v, sb, z_up);
            for (int c = 0; c < 3; ++c) out[c] -= sb[c];
        }
        return out[0] != 0 || out[1] != 0 || out[2] != 0;
    }
};

// The box of a vec3 attribute and its vertices that are not exactly (0, 0, 0).
struct Vec3Extent {
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    size_t moving = 0;
    size_t last = 0;  // the last moving vertex
};

Vec3Extent extent_of(const Vec3Source& s, size_t m) {
    Vec3Extent e;
    for (size_t v = 0; v < m; ++v) {
        float x[3];
        if (s.at(v, x)) ++e.moving, e.last = v;
        for (int c = 0; c < 3; ++c)
            e.lo[c] = std::min(e.lo[c], x[c]), e.hi[c] = std::max(e.hi[c], x[c]);
    }
    return e;
}

// A box of stored positions, grown one keyframe at a time.
struct Box {
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    void add(std::span<const float> key, size_t m, bool z_up) {
        for (size_t v = 0; v < m; ++v) {
            float x[3];
            store(&key[3 * v], x, z_up);
            for (int c = 0; c < 3; ++c)
                lo[c] = std::min(lo[c], x[c]), hi[c] = std::max(hi[c], x[c]);
        }
    }
    void add(const Box& b) {
        for (int c = 0; c < 3; ++c)
            lo[c] = std::min(lo[c], b.lo[c]), hi[c] = std::max(hi[c], b.hi[c]);
    }
};

// The views' bytes, written (in blocks) as each view is added.

void write_triangles(ViewOut& out, const std::vector<uint32_t>& triangles, int type) {
    if (type == kUnsignedInt) {
        out.write(triangles.data(), 4 * triangles.size());
        return;
    }
    size_t i = 0;
    write_indices(out, type, triangles.size(), [&] { return triangles[i++]; });
}

// #V by 4 colours in [0, 1] as normalized UNSIGNED_BYTE or UNSIGNED_SHORT.
void write_colors(ViewOut& out, std::span<const float> colors, int type) {
    const double scale = type == kUnsignedByte ? 255.0 : 65535.0;
    size_t i = 0;
    write_indices(out, type, colors.size(), [&] {
        // x * scale is exact in double and not negative: + 0.5 and truncation is lround.
        double x = std::clamp(double(colors[i++]), 0.0, 1.0);
        return uint32_t(x * scale + 0.5);
    });
}

// Every vertex's stored value.
void write_dense_vec3(ViewOut& out, const Vec3Source& s, size_t m) {
    std::vector<float> buf(3 * kBlock);
    for (size_t v0 = 0; v0 < m; v0 += kBlock) {
        size_t n = std::min(kBlock, m - v0);
        for (size_t i = 0; i < n; ++i) s.at(v0 + i, &buf[3 * i]);
        out.write(buf.data(), 12 * n);
    }
}

// The indices of the `moving` vertices whose stored value is not (0, 0, 0).
void write_sparse_indices(ViewOut& out, const Vec3Source& s, size_t moving, int type) {
    size_t v = 0;
    float x[3];
    write_indices(out, type, moving, [&] {
        while (!s.at(v, x)) ++v;
        return uint32_t(v++);
    });
}

// The stored values of those vertices, in vertex order.
void write_sparse_values(ViewOut& out, const Vec3Source& s, size_t m) {
    std::vector<float> buf;
    buf.reserve(3 * kBlock);
    float x[3];
    for (size_t v = 0; v < m; ++v) {
        if (!s.at(v, x)) continue;
        buf.insert(buf.end(), x, x + 3);
        if (buf.size() >= 3 * kBlock) {
            out.write(buf.data(), 4 * buf.size());
            buf.clear();
        }
    }
    out.write(buf.data(), 4 * buf.size());
}

// CUBICSPLINE outputs: in-tangent, value, out-tangent of w_1 ... w_p-1 per key; the values
// alone for a single key (a STEP sampler).
std::vector<float> spline_outputs(const CubicSplineKeys& keys, size_t targets) {
    const size_t n = keys.times.size(), p = keys.keyframes;
    std::vector<float> out;
    out.reserve(3 * n * targets);
    for (size_t i = 0; i < n; ++i) {
        for (size_t k = 1; k < p; ++k) out.push_back(float(keys.in_tangents[i * p + k]));
        for (size_t k = 1; k < p; ++k) out.push_back(float(keys.values[i * p + k]));
        for (size_t k = 1; k < p; ++k) out.push_back(float(keys.out_tangents[i * p + k]));
    }
    if (n == 1) out = std::vector<float>(out.begin() + targets, out.begin() + 2 * targets);
    return out;
}

class Planner {
public:
    Planner(LayoutInput input, const GltfOptions& options, AtomicFile& buffer)
        : in_(std::move(input)), options_(options) {
        out_.buffers.stream_to(buffer);
    }

    Layout plan() && {
        if (options_.compress)
            plan_compressed_mesh();
        else
            plan_mesh();
        for (const std::string* image : in_.embedded_images) {
            LayoutImage i;
            i.view = buffers().add_view(image->size(), 0, 0, [image](ViewOut& out) {
                out.write(image->data(), image->size());
            });
            out_.images.push_back(std::move(i));
        }
        plan_animation();
        return std::move(out_);
    }

private:
    size_t vertex_count() const { return in_.poses.vertex_count(); }
    size_t target_count() const {
        return in_.poses.keyframe_count() > 0 ? in_.poses.keyframe_count() - 1 : 0;
    }
    Buffers& buffers() { return out_.buffers; }

    // Dense or sparse morph targets, each decided as its keyframe is read: the reading
    // threads find a target's boxes and moving vertices, this thread writes it.
    void plan_mesh() {
        const PoseSet& poses = in_.poses;
        const float* base = poses.positions[0].data();
        const float* normals = in_.normals.data();
        const bool z_up = options_.z_up;
        // The base mesh, written while the first keyframes are read: its attributes, then
        // its indices (static too, and early in the file, so that they reach the disk
        // behind the bake rather than in its closing fsync).
        auto base_mesh = [&] {
            out_.position = add_vec3({base, nullptr, z_up}, true);
            out_.normal = add_vec3({normals, nullptr, z_up}, false);
            out_.color = poses.has_colors() ? add_colors() : -1;
            out_.uv = poses.has_uvs() ? add_uvs() : -1;
            if (in_.material_triangles)
                for (const std::vector<uint32_t>& t : *in_.material_triangles)
                    out_.material_indices.push_back(t.empty() ? -1 : add_triangle_indices(t));
            else
                out_.indices = add_triangle_indices(in_.triangles);
        };
        const size_t m = vertex_count();
        struct Extents {
            Vec3Extent position, normal;
        };
        std::vector<Extents> extents(in_.keyframes.slots());
        auto position_of = [&](const Keyframe& key) {
            return Vec3Source{key.positions.data(), base, z_up};
        };
        auto normal_of = [&](const Keyframe& key) {
            return Vec3Source{key.normals.data(), normals, z_up};
        };
        in_.keyframes.run(
            true,
            [&](const Keyframe& key, size_t slot) {
                extents[slot] = {extent_of(position_of(key), m), extent_of(normal_of(key), m)};
            },
            [&](const Keyframe& key, size_t slot) {
                int p = add_vec3(position_of(key), extents[slot].position, true);
                int n = add_vec3(normal_of(key), extents[slot].normal, false);
                out_.targets.push_back({p, n});
            },
            base_mesh);
    }

    // The grid over every keyframe's box: a first pass over the keyframes, which keeps
    // only the box (--compress must know the grid before it encodes anything).
    PositionGrid grid_of_keyframes() {
        const size_t m = vertex_count();
        const bool z_up = options_.z_up;
        Box box;
        box.add(in_.poses.positions[0], m, z_up);
        std::vector<Box> boxes(in_.keyframes.slots());
        in_.keyframes.run(
            false,
            [&](const Keyframe& key, size_t slot) {
                boxes[slot] = Box();
                boxes[slot].add(key.positions, m, z_up);
            },
            [&](const Keyframe&, size_t slot) { box.add(boxes[slot]); });
        return position_grid(box.lo, box.hi);
    }

    // --compress: the mesh quantized (KHR_mesh_quantization) and meshopt-encoded
    // (EXT_meshopt_compression), never sparse; see io/gltf_compress.h. The reading threads
    // encode the targets, this thread writes them in order.
    void plan_compressed_mesh() {
        const PoseSet& poses = in_.poses;
        const size_t m = vertex_count();
        const bool z_up = options_.z_up;
        out_.grid = grid_of_keyframes();
        const MeshCompressor mesh(*out_.grid, stored(poses.positions[0], m, z_up).data(),
                                  stored(in_.normals, m, z_up).data(), m);
        out_.position = add_compressed(mesh.positions(), kArrayBuffer);
        out_.normal = add_compressed(mesh.normals(), kArrayBuffer);
        out_.color = poses.has_colors()
                         ? add_compressed(MeshCompressor::colors(poses.colors[0]), kArrayBuffer)
                         : -1;
        out_.uv = poses.has_uvs() ? add_uvs() : -1;
        struct Encoded {
            CompressedAccessor position, normal;
        };
        std::vector<Encoded> encoded(in_.keyframes.slots());
        in_.keyframes.run(
            true,
            [&](const Keyframe& key, size_t slot) {
                encoded[slot] = {mesh.position_deltas(stored(key.positions, m, z_up).data()),
                                 mesh.normal_deltas(stored(key.normals, m, z_up).data())};
            },
            [&](const Keyframe&, size_t slot) {
                int p = add_compressed(std::move(encoded[slot].position), kArrayBuffer);
                int n = add_compressed(std::move(encoded[slot].normal), kArrayBuffer);
                out_.targets.push_back({p, n});
            });
        auto indices = [this](const std::vector<uint32_t>& t) {
            return add_compressed(MeshCompressor::triangles(t), kElementArrayBuffer);
        };
        if (in_.material_triangles)
            for (const std::vector<uint32_t>& t : *in_.material_triangles)
                out_.material_indices.push_back(t.empty() ? -1 : indices(t));
        else
            out_.indices = indices(in_.triangles);
    }

    void plan_animation() {
        const size_t targets = target_count();
        if (in_.times.empty() || targets == 0) return;
        if (in_.curves) {
            CubicSplineKeys keys =
                cubic_spline_keys(*in_.curves, in_.times.front(), in_.times.back());
            std::vector<float> out = spline_outputs(keys, targets);
            out_.interpolation = keys.times.size() == 1 ? "STEP" : "CUBICSPLINE";
            out_.input = add_floats(key_times_as_float(keys.times), true);
            out_.output = add_floats(std::move(out), false, targets);
        } else {
            out_.interpolation = in_.times.size() == 1 ? "STEP" : "LINEAR";
            out_.input = add_floats(key_times_as_float(in_.times), true);
            out_.output = add_floats(std::move(in_.weights), false, targets);
        }
    }

    int add_triangle_indices(const std::vector<uint32_t>& triangles) {
        uint32_t max_index = *std::max_element(triangles.begin(), triangles.end());
        Accessor a;
        a.component = index_type_for(max_index, true);
        a.count = triangles.size();
        a.view = buffers().add_view(a.count * component_size(a.component), kElementArrayBuffer, 0,
                                    [&triangles, type = a.component](ViewOut& out) {
                                        write_triangles(out, triangles, type);
                                    });
        return buffers().add_accessor(std::move(a));
    }

    // A vec3 float attribute of every vertex: dense, or for a morph target (s.b set) sparse
    // over the vertices whose stored delta is not exactly zero, as the options say.
    int add_vec3(const Vec3Source& s, bool bounds) {
        return add_vec3(s, extent_of(s, vertex_count()), bounds);
    }

    // The same, `e` being extent_of(s).
    int add_vec3(const Vec3Source& s, const Vec3Extent& e, bool bounds) {
        const size_t m = vertex_count();
        Accessor a;
        a.count = m;
        a.type = "VEC3";
        if (bounds) {
            a.min.assign(e.lo, e.lo + 3);
            a.max.assign(e.hi, e.hi + 3);
        }
        const int index_type = index_type_for(e.last, false);
        if (!is_sparse(s, e.moving, index_type))
            a.view = add_dense_vec3(s);
        else if (e.moving > 0)  // moving == 0: no view, no sparse: all zeros
            a.sparse = add_sparse_vec3(s, e.moving, index_type);
        return buffers().add_accessor(std::move(a));
    }

    // Whether a vec3 with `moving` vertices not (0, 0, 0) is stored sparse.
    bool is_sparse(const Vec3Source& s, size_t moving, int index_type) const {
        if (!s.b || options_.sparse == GltfOptions::Sparse::off) return false;
        const size_t dense = 12 * vertex_count();
        const size_t bytes = align4(moving * component_size(index_type)) + 12 * moving;
        return options_.sparse == GltfOptions::Sparse::on || bytes < dense;
    }

    int add_dense_vec3(const Vec3Source& s) {
        const size_t m = vertex_count();
        return buffers().add_view(12 * m, kArrayBuffer, 12,
                                  [s, m](ViewOut& out) { write_dense_vec3(out, s, m); });
    }

    // The indices and the values of the `moving` vertices not (0, 0, 0).
    SparsePart add_sparse_vec3(const Vec3Source& s, size_t moving, int index_type) {
        const size_t m = vertex_count();
        SparsePart p;
        p.count = moving;
        p.index_type = index_type;
        p.indices_view = buffers().add_view(moving * component_size(index_type), 0, 0,
                                            [s, moving, index_type](ViewOut& out) {
                                                write_sparse_indices(out, s, moving, index_type);
                                            });
        p.values_view = buffers().add_view(
            12 * moving, 0, 0, [s, m](ViewOut& out) { write_sparse_values(out, s, m); });
        return p;
    }

    // Pose 0's colours: normalized unsigned bytes when they are 8-bit values (lossless),
    // else normalized unsigned shorts.
    int add_colors() {
        std::span<const float> colors = in_.poses.colors[0];
        bool bytes = std::all_of(colors.begin(), colors.end(), [](float x) {
            double s = double(x) * 255.0;  // within 1e-3 of an integer (rint: inlined)
            return std::fabs(s - std::rint(s)) < 1e-3;
        });
        Accessor a;
        a.component = bytes ? kUnsignedByte : kUnsignedShort;
        a.normalized = true;
        a.count = vertex_count();
        a.type = "VEC4";
        const size_t size = component_size(a.component);
        a.view = buffers().add_view(
            4 * size * a.count, kArrayBuffer, int(4 * size),
            [colors, type = a.component](ViewOut& out) { write_colors(out, colors, type); });
        return buffers().add_accessor(std::move(a));
    }

    // Pose 0's texture coordinates as float (u, 1 - v): glTF's origin is the top left, the
    // files' the bottom left. Kept float under --compress too (meshopt-encoded, not
    // quantized: docs/appearance.md says why).
    int add_uvs() {
        const std::vector<float>& uvs = in_.poses.uvs;
        auto flipped = std::make_shared<std::vector<float>>(uvs.size());
        for (size_t i = 0; i < uvs.size(); i += 2) {
            (*flipped)[i] = uvs[i];
            (*flipped)[i + 1] = 1.0f - uvs[i + 1];
        }
        Accessor a;
        a.count = vertex_count();
        a.type = "VEC2";
        if (options_.compress) {
            a.view = buffers().add_meshopt_view(
                meshopt_encode(flipped->data(), a.count, 8, MeshoptMode::attributes), kArrayBuffer,
                8);
        } else {
            a.view = buffers().add_view(
                4 * flipped->size(), kArrayBuffer, 8,
                [flipped](ViewOut& out) { out.write(flipped->data(), 4 * flipped->size()); });
        }
        return buffers().add_accessor(std::move(a));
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
            a.view =
                buffers().add_meshopt_view(meshopt_encode(data.data(), 4 * data.size() / stride,
                                                          stride, MeshoptMode::attributes),
                                           0, 0);
            return buffers().add_accessor(std::move(a));
        }
        auto shared = std::make_shared<std::vector<float>>(std::move(data));
        a.view = buffers().add_view(4 * shared->size(), 0, 0, [shared](ViewOut& out) {
            out.write(shared->data(), 4 * shared->size());
        });
        return buffers().add_accessor(std::move(a));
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
        a.view = buffers().add_meshopt_view(std::move(c.view), target, stride);
        return buffers().add_accessor(std::move(a));
    }

    std::vector<float> key_times_as_float(const std::vector<double>& times) const {
        std::vector<float> out(times.begin(), times.end());
        for (size_t i = 1; i < out.size(); ++i)
            if (!(out[i] > out[i - 1]))
                throw InputError(in_.path + ": frame times " + std::to_string(times[i - 1]) +
                                 " and " + std::to_string(times[i]) +
                                 " are the same in float32; glTF needs increasing times "
                                 "(lower --fps)");
        return out;
    }

    LayoutInput in_;
    const GltfOptions& options_;
    Layout out_;
};

}  // namespace

Layout plan_layout(LayoutInput input, const GltfOptions& options, AtomicFile& buffer) {
    return Planner(std::move(input), options, buffer).plan();
}

}  // namespace kb::gltf

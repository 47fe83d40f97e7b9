#include "io/gltf_compress.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace kb {

namespace {

constexpr int kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125, kFloat = 5126;

// #V by 4 integers as an attribute (4 * sizeof(T) bytes a vertex: 4-byte aligned).
template <typename T>
CompressedAccessor attribute(const std::vector<T>& raw, int component, bool normalized,
                             const char* type, MeshoptFilter filter = MeshoptFilter::none) {
    CompressedAccessor a;
    a.component = component;
    a.normalized = normalized;
    a.type = type;
    a.count = raw.size() / 4;
    a.view = meshopt_encode(raw.data(), a.count, 4 * sizeof(T), MeshoptMode::attributes, filter);
    return a;
}

// Grid coordinates (4 per vertex, the 4th padding) with their bounds.
template <typename T>
CompressedAccessor grid_positions(const std::vector<T>& q, int component) {
    CompressedAccessor a = attribute(q, component, false, "VEC3");
    a.min.assign(3, INFINITY);
    a.max.assign(3, -INFINITY);
    for (size_t i = 0; i < q.size(); ++i)
        if (i % 4 < 3) {
            a.min[i % 4] = std::min(a.min[i % 4], double(q[i]));
            a.max[i % 4] = std::max(a.max[i % 4], double(q[i]));
        }
    return a;
}

// Floats as the input of the EXPONENTIAL filter (m * 2^e, a 24-bit mantissa m and an 8-bit
// exponent e per value), all with the one exponent that gives the largest magnitude `bits`
// bits: fixed point, each value within 2^(e-1) (2^-bits of the largest magnitude, or less).
// Neighbouring values then have similar bytes, which the vertex codec compresses far better
// than an exponent per value.
std::vector<uint32_t> exponential_fixed(const std::vector<float>& values, int bits) {
    float largest = 0;
    for (float v : values) largest = std::max(largest, std::fabs(v));
    int e = 0;
    if (largest > 0) {
        std::frexp(largest, &e);                    // largest < 2^e
        e = std::clamp(e - (bits - 1), -100, 100);  // the filter's range
    }
    std::vector<uint32_t> out(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
        long m = std::lround(std::ldexp(double(values[i]), -e));  // |m| <= 2^(bits - 1)
        out[i] = (uint32_t(m) & 0xFFFFFFu) | (uint32_t(e) << 24);
    }
    return out;
}

}  // namespace

const char* meshopt_mode_name(MeshoptMode mode) {
    return mode == MeshoptMode::triangles ? "TRIANGLES" : "ATTRIBUTES";
}

const char* meshopt_filter_name(MeshoptFilter filter) {
    switch (filter) {
        case MeshoptFilter::octahedral:
            return "OCTAHEDRAL";
        case MeshoptFilter::exponential:
            return "EXPONENTIAL";
        case MeshoptFilter::none:
            break;
    }
    return "NONE";
}

MeshoptView meshopt_encode(const void* raw, size_t count, size_t stride, MeshoptMode mode,
                           MeshoptFilter filter) {
    MeshoptView view;
    view.mode = mode;
    view.filter = filter;
    view.count = count;
    view.stride = stride;
    // EXT_meshopt_compression reads version 0 of the vertex codec and version 1 of the index
    // codec; the library's defaults differ between releases (the setting is the library's).
    meshopt_encodeVertexVersion(0);
    meshopt_encodeIndexVersion(1);
    if (mode == MeshoptMode::attributes) {
        if (stride % 4 != 0 || stride == 0 || stride > 256)
            throw std::logic_error("meshopt: vertex stride " + std::to_string(stride));
        view.data.resize(meshopt_encodeVertexBufferBound(count, stride));
        view.data.resize(
            meshopt_encodeVertexBuffer(view.data.data(), view.data.size(), raw, count, stride));
    } else {
        if ((stride != 2 && stride != 4) || count % 3 != 0)
            throw std::logic_error("meshopt: " + std::to_string(count) + " indices of " +
                                   std::to_string(stride) + " bytes");
        std::vector<uint32_t> indices(count);
        const auto* bytes = static_cast<const unsigned char*>(raw);
        for (size_t i = 0; i < count; ++i) {
            uint16_t s;
            if (stride == 2)
                std::memcpy(&s, bytes + 2 * i, 2), indices[i] = s;
            else
                std::memcpy(&indices[i], bytes + 4 * i, 4);
        }
        size_t vertices =
            indices.empty() ? 0 : size_t(*std::max_element(indices.begin(), indices.end())) + 1;
        view.data.resize(meshopt_encodeIndexBufferBound(count, vertices));
        view.data.resize(
            meshopt_encodeIndexBuffer(view.data.data(), view.data.size(), indices.data(), count));
    }
    if (view.data.empty()) throw std::logic_error("meshopt: encoding failed");
    return view;
}

std::vector<uint16_t> PositionGrid::quantize(const float* positions, size_t vertex_count) const {
    std::vector<uint16_t> q(4 * vertex_count, 0);
    for (size_t v = 0; v < vertex_count; ++v)
        for (int c = 0; c < 3; ++c) {
            double steps = (double(positions[3 * v + c]) - double(offset[c])) / double(scale);
            q[4 * v + c] = uint16_t(std::clamp(std::lround(steps), 0L, long(kPositionSteps)));
        }
    return q;
}

PositionGrid position_grid(const float lo[3], const float hi[3]) {
    PositionGrid g;
    double extent = 0;
    for (int c = 0; c < 3; ++c) {
        g.offset[c] = lo[c];
        extent = std::max(extent, double(hi[c]) - double(lo[c]));
    }
    float scale = float(extent / kPositionSteps);
    if (scale > 0 && std::isfinite(scale)) g.scale = scale;
    return g;
}

MeshCompressor::MeshCompressor(const PositionGrid& grid, const float* positions0,
                               const float* normals0, size_t vertex_count)
    : grid_(grid),
      vertex_count_(vertex_count),
      base_(grid.quantize(positions0, vertex_count)),
      normals_(normals0, normals0 + 3 * vertex_count) {
    std::vector<float> in(4 * vertex_count, 0.0f);
    for (size_t v = 0; v < vertex_count; ++v)
        std::copy(normals0 + 3 * v, normals0 + 3 * v + 3, &in[4 * v]);
    octahedral_.resize(4 * vertex_count);
    meshopt_encodeFilterOct(octahedral_.data(), vertex_count, 8, kNormalBits, in.data());
}

CompressedAccessor MeshCompressor::positions() const {
    return grid_positions(base_, kUnsignedShort);
}

CompressedAccessor MeshCompressor::normals() const {
    return attribute(octahedral_, kShort, true, "VEC3", MeshoptFilter::octahedral);
}

CompressedAccessor MeshCompressor::position_deltas(const float* positions) const {
    const std::vector<uint16_t> q = grid_.quantize(positions, vertex_count_);
    std::vector<int16_t> d(q.size());
    for (size_t i = 0; i < q.size(); ++i) d[i] = int16_t(int(q[i]) - int(base_[i]));
    return grid_positions(d, kShort);
}

CompressedAccessor MeshCompressor::normal_deltas(const float* normals) const {
    std::vector<float> d(normals, normals + 3 * vertex_count_);
    for (size_t i = 0; i < d.size(); ++i) d[i] -= normals_[i];
    std::vector<uint32_t> e = exponential_fixed(d, kNormalDeltaBits);
    CompressedAccessor a;
    a.component = kFloat;
    a.count = vertex_count_;
    a.view = meshopt_encode(e.data(), vertex_count_, 12, MeshoptMode::attributes,
                            MeshoptFilter::exponential);
    return a;
}

CompressedAccessor MeshCompressor::colors(std::span<const float> rgba) {
    std::vector<uint8_t> bytes(rgba.size());
    for (size_t i = 0; i < rgba.size(); ++i)
        bytes[i] = uint8_t(std::lround(std::clamp(double(rgba[i]), 0.0, 1.0) * 255.0));
    return attribute(bytes, kUnsignedByte, true, "VEC4");
}

CompressedAccessor MeshCompressor::triangles(const std::vector<uint32_t>& indices) {
    CompressedAccessor a;
    a.type = "SCALAR";
    a.count = indices.size();
    uint32_t largest = indices.empty() ? 0 : *std::max_element(indices.begin(), indices.end());
    if (uint64_t(largest) + 1 <= 0xFFFF) {  // the largest value is primitive restart
        a.component = kUnsignedShort;
        std::vector<uint16_t> shorts(indices.begin(), indices.end());
        a.view = meshopt_encode(shorts.data(), a.count, 2, MeshoptMode::triangles);
    } else {
        a.component = kUnsignedInt;
        a.view = meshopt_encode(indices.data(), a.count, 4, MeshoptMode::triangles);
    }
    return a;
}

}  // namespace kb

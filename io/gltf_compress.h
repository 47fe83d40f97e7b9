#pragma once
// The data of `--compress` (docs/gltf.md, "Compression"), as gltfpack writes it: positions on
// an integer grid (KHR_mesh_quantization), normals through meshopt's OCTAHEDRAL and
// EXPONENTIAL filters, and buffer views encoded with meshoptimizer's vertex and index codecs
// (EXT_meshopt_compression). The glTF writer lays the results out.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace kb {

enum class MeshoptMode { attributes, triangles };
enum class MeshoptFilter { none, octahedral, exponential };
const char* meshopt_mode_name(MeshoptMode mode);        // "ATTRIBUTES", "TRIANGLES"
const char* meshopt_filter_name(MeshoptFilter filter);  // "NONE", "OCTAHEDRAL", "EXPONENTIAL"

// One buffer view as EXT_meshopt_compression stores it.
struct MeshoptView {
    MeshoptMode mode = MeshoptMode::attributes;
    MeshoptFilter filter = MeshoptFilter::none;
    size_t count = 0;                 // elements (vertices, or indices for triangles)
    size_t stride = 0;                // bytes per element once decoded
    std::vector<unsigned char> data;  // encoded
};

// Encodes `count` elements of `stride` bytes: attributes (stride a multiple of 4, at most
// 256; `filter` says what the data already is) with meshopt's vertex codec (version 0),
// triangles (2- or 4-byte indices, a multiple of 3 of them) with its index codec (version 1).
MeshoptView meshopt_encode(const void* raw, size_t count, size_t stride, MeshoptMode mode,
                           MeshoptFilter filter = MeshoptFilter::none);

// Positions as integers on one uniform grid over every keyframe: q = round((p - offset) /
// scale), in [0, kPositionSteps] on each axis, and p = offset + scale * q, which the node's
// translation and scale apply. 2^15 - 1 steps, so that the difference of two keyframes' q
// (a morph target delta in the same units as the base) always fits an int16.
constexpr int kPositionSteps = 32767;

struct PositionGrid {
    float offset[3] = {0, 0, 0};
    float scale = 1;  // the same on every axis: a uniform node scale leaves normals alone
    // #V by 3 positions -> #V by 4 grid coordinates (the 4th 0: 8-byte aligned vertices).
    std::vector<uint16_t> quantize(const float* positions, size_t vertex_count) const;
};

// The grid whose box is lo..hi (the box of every keyframe), its longest side in
// kPositionSteps steps.
PositionGrid position_grid(const float lo[3], const float hi[3]);

// Base normals: octahedral, this many bits in 16-bit components (within 0.001 rad).
constexpr int kNormalBits = 12;

// Morph normal deltas keep this many bits of the largest delta of a target: fixed point with
// one exponent per target, a step of 1/256 when the deltas reach 1 to 2 (a normal that turns
// by more than 90 degrees).
constexpr int kNormalDeltaBits = 10;

// An accessor of the compressed mesh and its buffer view's data.
struct CompressedAccessor {
    int component = 0;  // glTF componentType
    bool normalized = false;
    const char* type = "VEC3";
    size_t count = 0;
    std::vector<double> min, max;  // POSITION only: the integers stored
    MeshoptView view;
};

// The mesh of --compress, one accessor at a time (so that a bake holds one target's data
// besides the base). Positions and normals are as stored (glTF axes), #V by 3.
class MeshCompressor {
public:
    MeshCompressor(const PositionGrid& grid, const float* positions0, const float* normals0,
                   size_t vertex_count);

    // Keyframe 0: grid coordinates (UNSIGNED_SHORT, not normalized).
    CompressedAccessor positions() const;
    // Keyframe 0's normals: octahedral (SHORT normalized, OCTAHEDRAL filter).
    CompressedAccessor normals() const;
    // A morph target: the keyframe's grid coordinates minus keyframe 0's (SHORT, not
    // normalized), so that base + delta is the keyframe's own grid point.
    CompressedAccessor position_deltas(const float* positions) const;
    // A morph target: the keyframe's normals minus keyframe 0's (FLOAT, EXPONENTIAL filter);
    // exactly 0 where a normal does not change, which the vertex codec stores in almost nothing.
    CompressedAccessor normal_deltas(const float* normals) const;
    // #V by 4 colours in [0, 1] as UNSIGNED_BYTE normalized.
    static CompressedAccessor colors(std::span<const float> rgba);
    // Triangle list indices: UNSIGNED_SHORT when every index + 1 fits, else UNSIGNED_INT.
    static CompressedAccessor triangles(const std::vector<uint32_t>& indices);

private:
    PositionGrid grid_;
    size_t vertex_count_;
    std::vector<uint16_t> base_;       // #V by 4 grid coordinates of keyframe 0
    std::vector<int16_t> octahedral_;  // #V by 4, the filter's input
    std::vector<float> normals_;       // #V by 3, keyframe 0's
};

}  // namespace kb

#pragma once
// Layout stage of the glTF writer: plans every accessor and buffer view of the document from
// the poses and the collected weights, buffer 0 going to its file as it is planned
// (io/gltf_buffer). Owns the data decisions: dense or sparse morph targets, index and colour
// component types, the --compress mesh (io/gltf_compress) and the animation's keys (sampled
// LINEAR or exact CUBICSPLINE). The morph targets come from passes over the keyframes
// (KeyframePass), so that a plan holds a few keyframes at a time, never all of them.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/pose_set.h"
#include "core/scheme_curves.h"
#include "io/gltf_buffer.h"
#include "io/gltf_compress.h"
#include "io/gltf_writer.h"

namespace kb::gltf {

// Keyframe k >= 1 as a pass over the morph targets sees it, in the poses' axes: #V by 3
// positions and (unless the pass asked for none) #V by 3 vertex normals.
struct Keyframe {
    size_t k = 0;
    std::span<const float> positions, normals;
};

// Passes over keyframes 1 ... p-1, which the writer reads as each pass goes.
class KeyframePass {
public:
    virtual ~KeyframePass() = default;
    // The keyframes a pass holds at once; `slot` below is below this.
    virtual size_t slots() const = 0;
    // Reads keyframes 1 ... p-1, up to slots() at once: prepare(keyframe, slot) for each on
    // the reading threads (in parallel, one slot each), then use(keyframe, slot) for each in
    // keyframe order, one at a time (while the next ones are read and prepared), a slot
    // being read again only once its keyframe has been used. `alongside`, when given, runs
    // once on one of the reading threads while the first keyframes are read (before any
    // use; alone when there is no keyframe to read): work that need not wait for them.
    // Throws what the reading throws (InputError: a pose that no longer reads, a non-finite
    // coordinate; the earliest keyframe's), or what prepare, use and alongside throw.
    using Step = std::function<void(const Keyframe&, size_t slot)>;
    virtual void run(bool normals, const Step& prepare, const Step& use,
                     const std::function<void()>& alongside = {}) = 0;
};

// What the layout is planned from.
struct LayoutInput {
    const std::string& path;                 // the output, for messages
    const PoseSet& poses;                    // pose 0's positions and colours, the static parts
    const std::vector<uint32_t>& triangles;  // of pose 0's faces
    const std::vector<float>& normals;       // pose 0's, in the poses' axes
    KeyframePass& keyframes;                 // the morph targets' poses
    const std::optional<WeightPolynomials>& curves;  // set: exact CUBICSPLINE keys
    const std::vector<double>& times;                // baked frame times
    std::vector<float> weights;                      // w_1 ... w_p-1 per frame (sampled)
    // The base colour textures to store in buffer 0 (a .glb), one view each in this order;
    // none for a .gltf, which references them beside the file.
    std::vector<const std::string*> embedded_images = {};
    // Several materials (poses.materials): each one's triangles (of its faces, as `triangles`
    // has them), one indices accessor each; null with one material.
    const std::vector<std::vector<uint32_t>>* material_triangles = nullptr;
};

// A base colour texture of the document: the buffer view of an embedded one (with its MIME
// type) or the URI of the file beside a .gltf.
struct LayoutImage {
    int view = -1;
    std::string mime, uri;
};

// The planned document: its buffers and which accessor is what.
struct Layout {
    Buffers buffers;
    std::optional<PositionGrid> grid;  // --compress: the node's transform
    int position = -1, normal = -1, color = -1, indices = -1;
    int uv = -1;  // TEXCOORD_0: pose 0's texture coordinates, v flipped (glTF's origin)
    // Several materials: each one's indices accessor (-1: no triangle), one primitive each.
    std::vector<int> material_indices;
    // The base colour textures (views planned here for embedded_images; MIME types and
    // URIs set by the writer) and each material's index among them (-1: none), one entry
    // for a single material; the document gives image i texture i.
    std::vector<LayoutImage> images;
    std::vector<int> material_images;
    std::vector<std::pair<int, int>> targets;  // POSITION, NORMAL per morph target
    int input = -1, output = -1;               // the sampler's; -1: no animation
    const char* interpolation = "LINEAR";
};

// Plans the layout, writing buffer 0 (but for the zeros padding its end: Buffers::finish) to
// `buffer`. Throws InputError when two key times are the same in float32, or from the
// keyframe passes.
Layout plan_layout(LayoutInput input, const GltfOptions& options, AtomicFile& buffer);

}  // namespace kb::gltf

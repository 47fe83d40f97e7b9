#pragma once
// The glTF 2.0 sink (docs/gltf.md): keyframe 0 as the base mesh, keyframes 1 ... p-1 as morph
// targets (deltas K_k - K_0), and the scheme's weights w_1 ... w_p-1 per frame as a
// `weights` animation. Needs no blended positions: base + sum_k w_k (K_k - K_0) =
// sum_k w_k K_k because the weights sum to 1.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/frame_sink.h"

namespace kb {

class ThreadPool;

struct GltfOptions {
    bool binary = true;  // one .glb; false: .gltf JSON plus a .bin beside it
    // sampled: LINEAR keys at every baked frame (exact at the frames, any scheme).
    // exact: CUBICSPLINE keys at the scheme's piece boundaries only, exact between frames
    // too; falls back to sampled (with a note) for bezier with more than 4 keyframes.
    enum class Curve { sampled, exact } curve = Curve::sampled;
    // Morph target accessors with few moving vertices (delta exactly 0 elsewhere) as sparse
    // accessors: when smaller (auto_), always (on), never (off).
    enum class Sparse { auto_, on, off } sparse = Sparse::auto_;
    // KHR_mesh_quantization + EXT_meshopt_compression, as gltfpack writes them: positions on
    // a 15-bit grid (the node's translation and scale map it back), octahedral normals,
    // every buffer view meshopt-encoded, no sparse accessors (`sparse` is ignored).
    // Every coordinate is within half a grid step (1.53e-5 of the longest side of the
    // keyframes' box) times sum_k |w_k| (1, or a little more where the weights overshoot).
    bool compress = false;
    // The poses are Z-up (Blender): positions and normals are stored rotated to glTF's Y-up,
    // (x, y, z) -> (x, z, -y), in the data itself (no node rotation).
    bool z_up = false;
};

// A sink writing `path` (.glb when options.binary, else .gltf plus gltf_buffer_path(path)),
// both through AtomicFile when finish() is called. begin() throws InputError when the poses
// have no faces. Non-fatal problems are appended to *notes (when not null) as one line of
// text each, without a prefix (print them as "Warning: <note>"), during begin() and
// finish(): an exact curve that fell back to sampled keys, more than 64 morph targets,
// colours that differ between poses (only pose 0's are written), --sparse on with --compress,
// and, on every --compress file, which readers take it (Blender's importer does not).
// The notes name CLI flags (--gltf-curve, --sparse, --compress, --fps) because GltfOptions
// mirrors those flags one to one and a note is read next to the command that was typed.
// finish() reads keyframes 1 ... p-1 (held or streamed, core/pose_set.h) on the threads of
// `pool` (null: one at a time), one per thread at a time, writing their targets in order as
// the next ones are read, so that it holds a few keyframes, never all of them; with
// --compress it reads them twice (the box, then the targets). Buffer 0 is streamed to the
// .bin, or for a .glb to the .glb's own temporary, put behind the JSON once it is known
// (docs/gltf.md#memory-and-reading). A keyframe with a non-finite coordinate is an
// InputError naming it, thrown before any output is final.
std::unique_ptr<FrameSink> make_gltf_writer(const std::string& path, const GltfOptions& options,
                                            std::vector<std::string>* notes,
                                            ThreadPool* pool = nullptr);

// The binary buffer written beside a .gltf: "out/anim.gltf" -> "out/anim.bin".
std::string gltf_buffer_path(const std::string& gltf_path);

// The base colour texture written beside a .gltf: "out/anim.gltf" -> "out/anim_basecolor.png"
// (".jpg" for image/jpeg); with several textures, texture `index`: "out/anim_basecolor_1.png".
std::string gltf_texture_path(const std::string& gltf_path, const std::string& mime,
                              std::optional<size_t> index = std::nullopt);

}  // namespace kb

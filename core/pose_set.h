#pragma once
// The keyframes of one bake: every pose's positions (and colours), one shared face list.
#include <atomic>
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/key_arrays.h"
#include "core/mesh.h"

namespace kb {

// Where a streamed pose set's keyframes come from: io/ reads them from the pose files
// (load_poses_streamed), stream_from_memory from a held set.
class KeySource {
public:
    virtual ~KeySource() = default;
    // Keyframe k (0 <= k < keyframe_count()) into `positions` (#V by 3, #V the set's
    // vertex_count(), so after split_corner_uvs) and, when the set blends colours, `colors`
    // (#V by 4; empty otherwise). Safe to call from several threads at once. Throws
    // InputError when the file no longer reads or no longer matches pose 0.
    virtual void read(size_t k, std::span<float> positions, std::span<float> colors) const = 0;
};

// The part of a streamed set's topology check that may end while the bake runs: the poses
// no frame of the bake reads (a slice's), compared with pose 0's bytes on a thread of the
// check's own (load_slice_poses' `unread`, with `defer`). A sink commits no file before wait() says
// true; false: some pose's bytes were not pose 0's (read whole it may still match, or not),
// and the run is done again with every pose checked before the first frame, so it ends as a
// whole run would, exit 2 naming the pose included.
class LaterCheck {
public:
    virtual ~LaterCheck() = default;
    // True once wait() would not block.
    virtual bool done() const = 0;
    // Blocks until every pose is checked (or a difference is found, or abandon()): true when
    // each had pose 0's bytes. From any thread. A non-zero `cancel` (polled) ends the wait
    // at once, with false.
    virtual bool wait(const std::atomic<int>* cancel = nullptr) const = 0;
    // wait(), checking the poses left on the threads of the pool the load ran on too: only
    // from the thread that ran the load, while that pool is idle. A non-zero `cancel` stops
    // it as abandon() does (then false).
    virtual bool settle(const std::atomic<int>* cancel = nullptr) = 0;
    // The run stops (interrupted): the poses not yet checked are not, and wait() says false.
    virtual void abandon() = 0;
};

// What a sink throws instead of committing when LaterCheck::wait() says false.
struct LaterCheckFailed : std::runtime_error {
    LaterCheckFailed()
        : std::runtime_error("a pose the bake does not read is not as pose 0 (checked again)") {}
};

struct PoseSet {
    std::vector<std::string> names;  // one per keyframe (the input paths)
    // One #V by 3 array per keyframe, in one block; in a streamed set, pose 0's only.
    KeyArrays positions;
    // Colours: one #V by 4 array per keyframe when every pose has them (blended), one array
    // (pose 0's, used for every frame) when only some do, or none. In a streamed set, pose 0's
    // only (or none).
    KeyArrays colors;
    // A streamed set: the keyframes are not held but read on demand from `source` (the bake
    // loop's window, core/key_window.h, holds the ones the next frames need). Null for a held
    // set, whose `positions` hold every keyframe.
    std::shared_ptr<const KeySource> source;
    size_t streamed_keys = 0;  // a streamed set's keyframe count
    // A streamed set: how many poses its topology check read whole (another layout than
    // pose 0's, or bytes that differ from it), each parsed in full rather than compared.
    size_t streamed_checked_whole = 0;
    bool streamed_colors_blend = false;  // a streamed set: every pose has colours
    // A streamed set whose check of the poses the bake does not read goes on (null: every
    // pose was checked before the load returned). Its verdict assumes those poses are as
    // pose 0, colours included.
    std::shared_ptr<LaterCheck> later_check;
    size_t streamed_checked_later = 0;   // how many poses it checks (0 without one)
    std::vector<uint32_t> face_offsets;  // shared faces, CSR as in Mesh
    std::vector<uint32_t> face_indices;
    // Texture coordinates, static like the faces: pose 0's (#V by 2, v up as in the files),
    // which every pose must carry too; empty when the poses have none.
    std::vector<float> uvs;
    // Per-corner texture coordinates of pose 0 until split_corner_uvs turns them into
    // per-vertex ones (then empty).
    std::vector<float> corner_uvs;
    // After split_corner_uvs: for each vertex added by the split, the input vertex it copies
    // (vertex m + i, m the vertex count of the files, copies vertex split_sources[i]).
    std::vector<uint32_t> split_sources;
    // The texture file: the one pose 0 names (resolved against its directory by
    // load_poses), or --texture; "" for none.
    std::string texture;
    std::vector<float> base_color;  // pose 0's material colour, RGBA; empty for none
    // Several materials, static like the faces (every pose must have the same): as in Mesh,
    // two or more and one index per face, or both empty (one material: texture, base_color).
    std::vector<Material> materials;
    std::vector<uint32_t> face_materials;

    bool streamed() const { return source != nullptr; }
    size_t keyframe_count() const { return source ? streamed_keys : positions.size(); }
    size_t vertex_count() const { return positions.length() / 3; }
    size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
    bool has_colors() const { return !colors.empty(); }
    bool blends_colors() const { return source ? streamed_colors_blend : colors.size() > 1; }
    bool has_uvs() const { return !uvs.empty(); }
    bool has_materials() const { return !materials.empty(); }
    // The colours keyframe k is drawn with: its own when colours blend, else pose 0's, or
    // null when the poses have none. A held set's only (or pose 0's): a streamed set holds
    // no other keyframe (read_keyframe reads it).
    const float* key_colors(size_t k) const {
        if (source && k != 0 && blends_colors())
            throw std::logic_error("key_colors: keyframe " + std::to_string(k) +
                                   " of a streamed pose set is not held");
        return blends_colors() ? colors[k].data() : has_colors() ? colors[0].data() : nullptr;
    }
    // The colours of a blended frame: `blended` (#V by 4) when colours blend, else pose 0's,
    // or null when the poses have none.
    const float* frame_colors(const float* blended) const {
        return blends_colors() ? blended : has_colors() ? colors[0].data() : nullptr;
    }
    // Floats per keyframe of positions (3 #V) and of blended colours (4 #V, or 0).
    size_t position_floats() const { return positions.length(); }
    size_t color_floats() const { return blends_colors() ? 4 * vertex_count() : 0; }
};

// Adds `mesh` as the next keyframe. The first pose defines vertex count, faces and texture
// coordinates; a later pose that differs throws InputError naming `name`, the first pose and
// how they differ ("vertex count 5124 vs 5120", "face 17 differs", "texture coordinates of
// vertex 12 (0.25, 0.5) differ from (0.25, 0.75)" beyond 1e-6, "no texture coordinates"). Returns a
// warning to print (or "") when colours are present in some poses but not all (the set falls back
// to pose 0's).
std::string add_pose(PoseSet& set, Mesh&& mesh, const std::string& name);

// The comparison add_pose makes: `mesh` (pose `name`) against `first` (pose 0 as read, before
// split_corner_uvs; its positions need not be there: `first_vertices` is its vertex count).
// Throws InputError as add_pose does; the positions and colours are not compared.
void check_same_topology(const Mesh& first, size_t first_vertices, const std::string& first_name,
                         const Mesh& mesh, const std::string& name);

// Keyframe k's positions (position_floats()) and, when colours blend, colours (color_floats())
// into the arrays given: copied from a held set, read from a streamed set's source.
void read_keyframe(const PoseSet& set, size_t k, std::span<float> positions,
                   std::span<float> colors);

// A streamed set's source, counting the keyframes read through it (from any thread).
class CountingKeySource final : public KeySource {
public:
    explicit CountingKeySource(std::shared_ptr<const KeySource> source)
        : source_(std::move(source)) {}
    void read(size_t k, std::span<float> positions, std::span<float> colors) const override {
        source_->read(k, positions, colors);
        count_.fetch_add(1, std::memory_order_relaxed);
    }
    size_t count() const { return count_.load(); }

private:
    std::shared_ptr<const KeySource> source_;
    mutable std::atomic<size_t> count_{0};
};

// Puts a CountingKeySource in front of a streamed set's source and returns it; null for a
// held set.
std::shared_ptr<const CountingKeySource> count_reads(PoseSet& set);

// `held` as a streamed set whose source reads its keyframes from memory (tests, benchmarks):
// every code path of a streamed bake without files.
PoseSet stream_from_memory(PoseSet held);

// Per-corner texture coordinates -> per-vertex ones, as glTF and the mesh formats need:
// corners of one vertex that carry different UVs get a vertex each. The first corner of a
// vertex (in face order) keeps it; each other distinct UV of that vertex adds one vertex at
// the end, which copies the original's position (in every pose) and colour, so it moves
// exactly as its original. The split depends only on pose 0's faces and corner UVs, which
// every pose shares, so it is the same for every pose. A vertex no corner uses gets (0, 0).
// No-op without corner UVs.
void split_corner_uvs(PoseSet& set);

}  // namespace kb

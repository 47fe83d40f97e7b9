// The glTF sink: checks the poses in begin(), collects each frame's weights, and in finish()
// drives the write stages, as gltfpack separates them:
//   io/gltf_layout    plans the accessors and buffer views (dense or sparse, --compress)
//   io/gltf_buffer    places the views in the buffers and streams buffer 0 to a file
//   io/gltf_document  the JSON of the plan (io/gltf_json writes it)
//   io/gltf_glb       the .glb container; a .gltf is written here, with its .bin beside it
// The keyframes are read here (PoseReader), on the threads of the pool, as the layout's
// passes over them go: besides the pose set, the writer holds pose 0's normals and one
// keyframe's data per reading thread, never all of them (docs/gltf.md#memory-and-reading).
#include "io/gltf_writer.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>

#include "core/error.h"
#include "core/normals.h"
#include "core/scheme_curves.h"
#include "core/thread_pool.h"
#include "core/triangulate.h"
#include "io/atomic_file.h"
#include "io/gltf_document.h"
#include "io/gltf_glb.h"
#include "io/gltf_json.h"
#include "io/gltf_layout.h"
#include "io/texture_file.h"

namespace kb {

std::string gltf_buffer_path(const std::string& gltf_path) {
    return std::filesystem::path(gltf_path).replace_extension(".bin").string();
}

std::string gltf_texture_path(const std::string& gltf_path, const std::string& mime,
                              std::optional<size_t> index) {
    std::filesystem::path p(gltf_path);
    return (p.parent_path() / (p.stem().string() + "_basecolor" +
                               (index ? "_" + std::to_string(*index) : std::string()) +
                               (mime == "image/jpeg" ? ".jpg" : ".png")))
        .string();
}

namespace {

constexpr size_t kManyTargets = 64;  // engines commonly stop around here

constexpr size_t kFacesPerRun = 16384;  // fewer: the hand-off costs more than the work

// triangulate() with the faces split into one run per thread of `pool` (null: one run): a
// face's triangles depend only on it, so the runs' triangles, concatenated in face order,
// are the triangles of one call. A face with an index out of range goes to one call, for
// its message.
std::vector<uint32_t> triangulate_on(ThreadPool* pool, const float* positions, size_t m,
                                     const std::vector<uint32_t>& offsets,
                                     const std::vector<uint32_t>& indices) {
    const size_t faces = offsets.empty() ? 0 : offsets.size() - 1;
    const size_t runs = pool ? std::min(size_t(pool->thread_count()), faces / kFacesPerRun) : 1;
    if (runs <= 1 || std::ranges::any_of(indices, [m](uint32_t i) { return i >= m; }))
        return triangulate(positions, m, offsets, indices);
    std::vector<std::vector<uint32_t>> parts(runs);
    pool->run(runs, [&](size_t r) {
        const size_t first = faces * r / runs, last = faces * (r + 1) / runs;
        parts[r] =
            triangulate(positions, m, std::span(offsets).subspan(first, last - first + 1), indices);
    });
    size_t total = 0;
    for (const std::vector<uint32_t>& part : parts) total += part.size();
    std::vector<uint32_t> out;
    out.reserve(total);
    for (const std::vector<uint32_t>& part : parts) out.insert(out.end(), part.begin(), part.end());
    return out;
}

// Keyframes 1 ... p-1 for the layout's passes: read on every thread of the pool, each thread
// reading the next keyframe (parsing the pose files is most of a bake) into its slot,
// checking it for non-finite coordinates and, when asked, giving it its vertex normals; the
// keyframes are then used in order, one at a time, while the next ones are read
// (ThreadPool::run_ordered). A held set's keyframes are used where they are; a streamed
// set's are read into the slots.
class PoseReader final : public gltf::KeyframePass {
public:
    PoseReader(const PoseSet& poses, const std::vector<uint32_t>& triangles, ThreadPool* pool,
               const std::atomic<int>* cancel)
        : poses_(poses), triangles_(triangles), pool_(pool), cancel_(cancel) {}

    size_t slots() const override { return pool_ ? size_t(pool_->thread_count()) : 1; }

    void run(bool normals, const Step& prepare, const Step& use,
             const std::function<void()>& alongside) override {
        const size_t p = poses_.keyframe_count();
        const size_t keys = p > 0 ? p - 1 : 0;
        std::vector<Slot>& slots = slots_;  // kept from pass to pass, buffers and all
        slots.resize(pool_ ? pool_->ordered_slots(keys) : 1);
        auto take = [&](size_t i, size_t s) {
            if (cancel_ && cancel_->load()) throw Cancelled{cancel_->load()};
            read(i + 1, normals, slots[s]);
            prepare(slots[s].key, s);
        };
        auto give = [&](size_t, size_t s) {
            colors_differ_ = colors_differ_ || slots[s].colors_differ;
            use(slots[s].key, s);
        };
        if (pool_) {
            // `alongside` on a reading thread, so that it starts at once.
            pool_->run_ordered(keys, take, give, alongside);
            return;
        }
        if (alongside) alongside();
        for (size_t i = 0; i < keys; ++i) take(i, 0), give(i, 0);
    }

    // Whether a keyframe read so far has colours other than pose 0's.
    bool colors_differ() const { return colors_differ_; }

private:
    // n floats, allocated once and never zero-filled: every float is written before use.
    struct Floats {
        std::unique_ptr<float[]> data;
        size_t size = 0;
        std::span<float> of(size_t n) {
            if (n != size) data.reset(new float[n]), size = n;
            return {data.get(), n};
        }
    };
    struct Slot {
        Floats positions, colors, normals;  // a streamed set's keyframe
        bool colors_differ = false;
        gltf::Keyframe key;
    };

    void read(size_t k, bool normals, Slot& slot) const {
        const PoseSet& poses = poses_;
        const size_t m = poses.vertex_count();
        std::span<const float> positions, colors;
        if (poses.streamed()) {
            std::span<float> to = slot.positions.of(poses.position_floats());
            std::span<float> colors_to = slot.colors.of(poses.color_floats());
            read_keyframe(poses, k, to, colors_to);
            positions = to;
            colors = colors_to;
        } else {
            positions = poses.positions[k];
            if (poses.blends_colors()) colors = poses.colors[k];
        }
        for (size_t i = 0; i < 3 * m; ++i)
            if (!std::isfinite(positions[i]))
                throw InputError(gltf_pose_name(poses, k) + ": vertex " + std::to_string(i / 3) +
                                 " has a non-finite coordinate");
        slot.colors_differ = poses.blends_colors() && !std::ranges::equal(colors, poses.colors[0]);
        slot.key = {k, positions, {}};
        if (!normals) return;
        std::span<float> n = slot.normals.of(3 * m);
        vertex_normals(positions.data(), m, triangles_.data(), triangles_.size() / 3, n.data());
        slot.key.normals = n;
    }

    const PoseSet& poses_;
    const std::vector<uint32_t>& triangles_;
    ThreadPool* pool_;
    const std::atomic<int>* cancel_;
    std::vector<Slot> slots_;
    bool colors_differ_ = false;
};

class GltfWriter final : public FrameSink {
public:
    GltfWriter(std::string path, const GltfOptions& options, std::vector<std::string>* notes,
               ThreadPool* pool)
        : path_(std::move(path)), options_(options), notes_(notes), pool_(pool) {}

    bool needs_positions() const override { return false; }

    void begin(const BakeContext& context) override {
        poses_ = &context.poses;
        cancel_ = context.cancel;
        check_poses();
        prepare_mesh();
        key_times_ = context.timeline.key_times;
        choose_curves(context.scheme);
        note_limits();
        times_.clear();
        weights_.clear();
        times_.reserve(size_t(context.range.count()));
        if (!curves_) weights_.reserve(size_t(context.range.count()) * target_count());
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
        // The base colour textures, when the poses have UVs and name them: one image per
        // distinct file (checked by the command already; a file that changed since is a note,
        // and the bake goes on without it).
        std::vector<TextureFile> textures;
        std::vector<int> material_images = read_textures(textures);
        std::vector<const std::string*> embedded;
        if (options_.binary)
            for (const TextureFile& t : textures) embedded.push_back(&t.bytes);
        // Buffer 0 is written as it is planned: to the .bin itself (a .gltf), or to the
        // .glb's temporary, which becomes the .glb once its header and JSON are put in front
        // (gltf::write_glb: in place where the filesystem can, else copied behind them into
        // another; named after the .glb either way, so that an error writing it names the
        // output). Neither is final until the whole is written.
        AtomicFile bin(options_.binary ? path_ : gltf_buffer_path(path_));
        PoseReader keyframes(*poses_, triangles_, pool_, cancel_);
        gltf::Layout layout = gltf::plan_layout(
            {path_, *poses_, triangles_, normals_, keyframes, curves_, times_, std::move(weights_),
             std::move(embedded), poses_->has_materials() ? &material_triangles_ : nullptr},
            options_, bin);
        layout.buffers.finish();
        if (keyframes.colors_differ())
            note(path_ + ": vertex colours change between poses; glTF morph targets do " +
                 "not carry colour portably, so the file has pose 0's colours");
        layout.material_images = std::move(material_images);
        std::vector<std::string> image_paths;
        if (!options_.binary) layout.images.resize(textures.size());
        for (size_t i = 0; i < textures.size(); ++i) {
            layout.images[i].mime = textures[i].mime;
            if (!options_.binary) {
                image_paths.push_back(textures.size() == 1
                                          ? gltf_texture_path(path_, textures[i].mime)
                                          : gltf_texture_path(path_, textures[i].mime, i));
                layout.images[i].uri =
                    uri_escape(std::filesystem::path(image_paths.back()).filename().string());
            }
        }
        std::string json = gltf_document(layout, *poses_, path_, options_);
        if (cancel_ && cancel_->load()) throw Cancelled{cancel_->load()};
        if (options_.binary) {
            gltf::write_glb(path_, std::move(json), layout.buffers, bin);
            outputs_ = {path_};
        } else {
            write_gltf_and_bin(json, bin, image_paths, textures);
        }
    }

    std::vector<std::string> outputs() const override { return outputs_; }

private:
    size_t target_count() const {
        return poses_->keyframe_count() > 0 ? poses_->keyframe_count() - 1 : 0;
    }
    std::string source() const { return poses_->names.empty() ? path_ : poses_->names[0]; }
    void note(std::string s) {
        if (notes_) notes_->push_back(std::move(s));
    }

    // The distinct texture files of the materials (one material: the poses' texture), read
    // into `textures` (a problem is a note, and that texture left out), and each material's
    // index among them (-1: none).
    std::vector<int> read_textures(std::vector<TextureFile>& textures) {
        const PoseSet& poses = *poses_;
        std::vector<std::string> wanted;  // per material
        if (poses.has_materials())
            for (const Material& m : poses.materials) wanted.push_back(m.texture);
        else
            wanted.push_back(poses.texture);
        std::vector<int> images(wanted.size(), -1);
        if (!poses.has_uvs()) return images;
        std::vector<std::string> paths;  // of `textures`, and those that failed (index -2)
        std::vector<int> index;
        for (size_t m = 0; m < wanted.size(); ++m) {
            if (wanted[m].empty()) continue;
            auto it = std::find(paths.begin(), paths.end(), wanted[m]);
            if (it != paths.end()) {
                images[m] = index[size_t(it - paths.begin())];
                continue;
            }
            std::string problem;
            std::optional<TextureFile> t = read_gltf_texture(wanted[m], problem);
            paths.push_back(wanted[m]);
            if (!t) {
                note(problem + ": written without the texture");
                index.push_back(-1);
                continue;
            }
            index.push_back(int(textures.size()));
            images[m] = index.back();
            textures.push_back(std::move(*t));
        }
        return images;
    }

    // Faces and finite coordinates of the keyframes held (every one of a held set, pose 0 of
    // a streamed one; PoseReader checks the others as it reads them), or InputError.
    void check_poses() const {
        const PoseSet& poses = *poses_;
        if (poses.face_count() == 0)
            throw InputError(source() + ": glTF output needs faces; the poses are a point cloud");
        const size_t m = poses.vertex_count();
        for (size_t k = 0; k < poses.positions.size(); ++k)
            for (size_t i = 0; i < 3 * m; ++i)
                if (!std::isfinite(poses.positions[k][i]))
                    throw InputError(gltf_pose_name(poses, k) + ": vertex " +
                                     std::to_string(i / 3) + " has a non-finite coordinate");
    }

    // Pose 0's faces as triangles and its vertex normals (the other keyframes' are found as
    // they are read).
    void prepare_mesh() {
        const PoseSet& poses = *poses_;
        const size_t m = poses.vertex_count();
        if (poses.has_materials()) {
            // Each material's faces triangulated alone (a face's triangles depend only on
            // it); all of them, in material order, for the normals.
            material_triangles_.assign(poses.materials.size(), {});
            std::vector<uint32_t> offsets{0}, indices;
            triangles_.clear();
            for (size_t mat = 0; mat < poses.materials.size(); ++mat) {
                offsets.assign(1, 0);
                indices.clear();
                for (size_t f = 0; f < poses.face_count(); ++f) {
                    if (poses.face_materials[f] != mat) continue;
                    indices.insert(indices.end(),
                                   poses.face_indices.begin() + poses.face_offsets[f],
                                   poses.face_indices.begin() + poses.face_offsets[f + 1]);
                    offsets.push_back(uint32_t(indices.size()));
                }
                material_triangles_[mat] =
                    triangulate_on(pool_, poses.positions[0].data(), m, offsets, indices);
                triangles_.insert(triangles_.end(), material_triangles_[mat].begin(),
                                  material_triangles_[mat].end());
            }
        } else {
            triangles_ = triangulate_on(pool_, poses.positions[0].data(), m, poses.face_offsets,
                                        poses.face_indices);
        }
        if (triangles_.empty())
            throw InputError(source() +
                             ": glTF output needs faces; no face has 3 distinct vertices");
        normals_ = vertex_normals(poses.positions[0].data(), m, triangles_);
    }

    // --gltf-curve exact: the scheme's polynomials, when cubic splines can hold them.
    void choose_curves(Scheme scheme) {
        curves_.reset();
        if (options_.curve != GltfOptions::Curve::exact) return;
        curves_ = scheme_weight_polynomials(scheme, key_times_);
        const size_t p = poses_->keyframe_count();
        if (!curves_)
            note(path_ + ": --gltf-curve exact: the " + scheme_name(scheme) + " scheme over " +
                 std::to_string(p) + " keyframes has degree " +
                 std::to_string(scheme_degree(scheme, p)) +
                 ", more than glTF's cubic splines can hold; wrote sampled LINEAR keys");
    }

    // Notes on what the file cannot carry as asked, or what viewers may not load.
    void note_limits() {
        const size_t targets = target_count();
        // Which readers take a compressed file (docs/gltf.md#compression---compress): a tool
        // without a meshopt decoder refuses it, so say so where the file is written.
        if (options_.compress)
            note(path_ +
                 ": written with EXT_meshopt_compression and KHR_mesh_quantization, which "
                 "three.js (with a meshopt decoder), Babylon.js 5+ and recent gltfpack read; "
                 "Blender's importer (3.4 through 5.1) does not: bake without --compress for "
                 "Blender");
        if (options_.compress && options_.sparse == GltfOptions::Sparse::on)
            note(path_ +
                 ": --sparse on does not apply with --compress; the targets are dense "
                 "(meshopt packs their zero deltas to almost nothing)");
        if (targets > kManyTargets)
            note(path_ + ": " + std::to_string(targets) +
                 " morph targets; many engines and viewers load at most " +
                 std::to_string(kManyTargets) + " (use fewer keyframes)");
        // Colours that change between poses: noted in finish(), as the poses are read.
    }

    // A .gltf: the JSON, buffer 0 in the .bin beside it and the textures (when there are
    // any) beside it too, each complete or not at all.
    void write_gltf_and_bin(const std::string& json, AtomicFile& bin,
                            const std::vector<std::string>& image_paths,
                            const std::vector<TextureFile>& images) {
        const std::string bin_path = bin.path();
        std::vector<std::unique_ptr<AtomicFile>> textures;
        for (size_t i = 0; i < images.size(); ++i) {
            textures.push_back(std::make_unique<AtomicFile>(image_paths[i]));
            textures.back()->write(images[i].bytes);
        }
        AtomicFile file(path_);
        file.write(json);
        bin.commit();
        for (auto& t : textures) t->commit();
        file.commit();
        outputs_ = {path_};
        outputs_.insert(outputs_.end(), image_paths.begin(), image_paths.end());
        outputs_.push_back(bin_path);
    }

    std::string path_;
    GltfOptions options_;
    std::vector<std::string>* notes_;
    ThreadPool* pool_;  // null: the keyframes are read on the calling thread
    const std::atomic<int>* cancel_ = nullptr;

    const PoseSet* poses_ = nullptr;
    std::vector<double> key_times_;
    std::vector<uint32_t> triangles_;
    std::vector<std::vector<uint32_t>> material_triangles_;  // several materials: each one's
    std::vector<float> normals_;                             // pose 0's, in the poses' axes
    std::optional<WeightPolynomials> curves_;                // set: exact CUBICSPLINE keys
    std::vector<double> times_;                              // baked frame times
    std::vector<float> weights_;                             // w_1 ... w_p-1 per frame (sampled)
    std::vector<std::string> outputs_;
};

}  // namespace

std::unique_ptr<FrameSink> make_gltf_writer(const std::string& path, const GltfOptions& options,
                                            std::vector<std::string>* notes, ThreadPool* pool) {
    return std::make_unique<GltfWriter>(path, options, notes, pool);
}

}  // namespace kb

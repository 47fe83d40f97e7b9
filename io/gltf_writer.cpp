// The glTF sink: checks the poses in begin(), collects each frame's weights, and in finish()
// drives the write stages, as gltfpack separates them:
//   io/gltf_layout    plans the accessors and buffer views (dense or sparse, --compress)
//   io/gltf_buffer    places the views in the buffers and streams buffer 0
//   io/gltf_document  the JSON of the plan (io/gltf_json writes it)
//   io/gltf_glb       the .glb container; a .gltf is written here, with its .bin beside it
#include "io/gltf_writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "core/error.h"
#include "core/normals.h"
#include "core/scheme_curves.h"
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

std::string gltf_texture_path(const std::string& gltf_path, const std::string& mime) {
    std::filesystem::path p(gltf_path);
    return (p.parent_path() /
            (p.stem().string() + "_basecolor" + (mime == "image/jpeg" ? ".jpg" : ".png")))
        .string();
}

namespace {

constexpr size_t kManyTargets = 64;  // engines commonly stop around here

class GltfWriter final : public FrameSink {
public:
    GltfWriter(std::string path, const GltfOptions& options, std::vector<std::string>* notes)
        : path_(std::move(path)), options_(options), notes_(notes) {}

    bool needs_positions() const override { return false; }

    void begin(const BakeContext& context) override {
        poses_ = &context.poses;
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
        // The base colour texture, when the poses have UVs and name one (checked by the
        // command already; a file that changed since is a note, and the bake goes on).
        std::optional<TextureFile> texture;
        if (poses_->has_uvs() && !poses_->texture.empty()) {
            std::string problem;
            texture = read_texture_file(poses_->texture, problem);
            if (!texture) note(problem + ": written without the texture");
        }
        gltf::Layout layout = gltf::plan_layout(
            {path_, *poses_, triangles_, normals_, curves_, times_, std::move(weights_),
             texture && options_.binary ? &texture->bytes : nullptr},
            options_);
        std::string image_path;
        if (texture) {
            layout.image_mime = texture->mime;
            if (!options_.binary) {
                image_path = gltf_texture_path(path_, texture->mime);
                layout.image_uri =
                    uri_escape(std::filesystem::path(image_path).filename().string());
            }
        }
        std::string json = gltf_document(layout, *poses_, path_, options_);
        if (options_.binary) {
            gltf::write_glb(path_, std::move(json), layout.buffers);
            outputs_ = {path_};
        } else {
            write_gltf_and_bin(json, layout.buffers, image_path,
                               texture ? &texture->bytes : nullptr);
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

    // Faces and finite coordinates, or InputError.
    void check_poses() const {
        const PoseSet& poses = *poses_;
        if (poses.face_count() == 0)
            throw InputError(source() + ": glTF output needs faces; the poses are a point cloud");
        const size_t m = poses.vertex_count();
        for (size_t k = 0; k < poses.keyframe_count(); ++k)
            for (size_t i = 0; i < 3 * m; ++i)
                if (!std::isfinite(poses.positions[k][i]))
                    throw InputError(gltf_pose_name(poses, k) + ": vertex " +
                                     std::to_string(i / 3) + " has a non-finite coordinate");
    }

    // Pose 0's faces as triangles and every keyframe's vertex normals.
    void prepare_mesh() {
        const PoseSet& poses = *poses_;
        const size_t m = poses.vertex_count();
        triangles_ =
            triangulate(poses.positions[0].data(), m, poses.face_offsets, poses.face_indices);
        if (triangles_.empty())
            throw InputError(source() +
                             ": glTF output needs faces; no face has 3 distinct vertices");
        normals_.clear();
        for (const auto& key : poses.positions)
            normals_.push_back(vertex_normals(key.data(), m, triangles_));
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
        const PoseSet& poses = *poses_;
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
        for (size_t k = 1; k < poses.colors.size(); ++k)
            if (!std::ranges::equal(poses.colors[k], poses.colors[0])) {
                note(path_ + ": vertex colours change between poses; glTF morph targets do " +
                     "not carry colour portably, so the file has pose 0's colours");
                break;
            }
    }

    // A .gltf: the JSON, buffer 0 in the .bin beside it and the texture (when there is one)
    // beside it too, each complete or not at all.
    void write_gltf_and_bin(const std::string& json, const gltf::Buffers& buffers,
                            const std::string& image_path, const std::string* image) {
        const std::string bin_path = gltf_buffer_path(path_);
        AtomicFile bin(bin_path);
        buffers.write(bin);
        std::optional<AtomicFile> texture;
        if (image) {
            texture.emplace(image_path);
            texture->write(*image);
        }
        AtomicFile file(path_);
        file.write(json);
        bin.commit();
        if (texture) texture->commit();
        file.commit();
        outputs_ = {path_, bin_path};
        if (texture) outputs_.insert(outputs_.begin() + 1, image_path);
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
    std::vector<std::string> outputs_;
};

}  // namespace

std::unique_ptr<FrameSink> make_gltf_writer(const std::string& path, const GltfOptions& options,
                                            std::vector<std::string>* notes) {
    return std::make_unique<GltfWriter>(path, options, notes);
}

}  // namespace kb

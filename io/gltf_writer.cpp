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
        // The base colour textures, when the poses have UVs and name them: one image per
        // distinct file (checked by the command already; a file that changed since is a note,
        // and the bake goes on without it).
        std::vector<TextureFile> textures;
        std::vector<int> material_images = read_textures(textures);
        std::vector<const std::string*> embedded;
        if (options_.binary)
            for (const TextureFile& t : textures) embedded.push_back(&t.bytes);
        gltf::Layout layout = gltf::plan_layout(
            {path_, *poses_, triangles_, normals_, curves_, times_, std::move(weights_),
             std::move(embedded), poses_->has_materials() ? &material_triangles_ : nullptr},
            options_);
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
        if (options_.binary) {
            gltf::write_glb(path_, std::move(json), layout.buffers);
            outputs_ = {path_};
        } else {
            write_gltf_and_bin(json, layout.buffers, image_paths, textures);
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
                    triangulate(poses.positions[0].data(), m, offsets, indices);
                triangles_.insert(triangles_.end(), material_triangles_[mat].begin(),
                                  material_triangles_[mat].end());
            }
        } else {
            triangles_ =
                triangulate(poses.positions[0].data(), m, poses.face_offsets, poses.face_indices);
        }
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

    // A .gltf: the JSON, buffer 0 in the .bin beside it and the textures (when there are
    // any) beside it too, each complete or not at all.
    void write_gltf_and_bin(const std::string& json, const gltf::Buffers& buffers,
                            const std::vector<std::string>& image_paths,
                            const std::vector<TextureFile>& images) {
        const std::string bin_path = gltf_buffer_path(path_);
        AtomicFile bin(bin_path);
        buffers.write(bin);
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

    const PoseSet* poses_ = nullptr;
    std::vector<double> key_times_;
    std::vector<uint32_t> triangles_;
    std::vector<std::vector<uint32_t>> material_triangles_;  // several materials: each one's
    std::vector<std::vector<float>> normals_;                // per keyframe, in the poses' axes
    std::optional<WeightPolynomials> curves_;                // set: exact CUBICSPLINE keys
    std::vector<double> times_;                              // baked frame times
    std::vector<float> weights_;                             // w_1 ... w_p-1 per frame (sampled)
    std::vector<std::string> outputs_;
};

}  // namespace

std::unique_ptr<FrameSink> make_gltf_writer(const std::string& path, const GltfOptions& options,
                                            std::vector<std::string>* notes) {
    return std::make_unique<GltfWriter>(path, options, notes);
}

}  // namespace kb

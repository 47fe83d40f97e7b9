#include "io/gltf_document.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "io/gltf_json.h"

namespace kb {

namespace {

constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr const char* kQuantization = "KHR_mesh_quantization";

// The name of morph target k (pose k): its pose's file stem, made unique among `taken`.
std::string target_name(const PoseSet& poses, size_t k, const std::vector<std::string>& taken) {
    std::string stem = valid_utf8(std::filesystem::path(gltf_pose_name(poses, k)).stem().string());
    if (stem.empty()) stem = "pose_" + std::to_string(k);
    std::string name = stem;
    for (int n = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++n)
        name = stem + "_" + std::to_string(n);
    return name;
}

class Document {
public:
    Document(const gltf::Layout& layout, const PoseSet& poses, const std::string& path,
             const GltfOptions& options)
        : layout_(layout), poses_(poses), path_(path), options_(options) {}

    std::string json() && {
        const std::string name = valid_utf8(std::filesystem::path(path_).stem().string());
        j_.begin_object();
        asset();
        scene(name);
        mesh(name);
        material();
        if (layout_.input >= 0) animation();
        accessors();
        buffer_views();
        buffers();
        j_.end_object();
        return j_.take();
    }

private:
    void asset() {
        j_.key("asset").begin_object();
        j_.field("generator", "keybake " KEYBAKE_VERSION).field("version", "2.0");
        j_.end_object();
        if (options_.compress)
            for (const char* list : {"extensionsUsed", "extensionsRequired"})
                j_.key(list).begin_array().value(kMeshopt).value(kQuantization).end_array();
    }

    void scene(const std::string& name) {
        j_.field("scene", 0);
        j_.key("scenes").begin_array().begin_object();
        j_.key("nodes").begin_array().value(0).end_array();
        j_.end_object().end_array();
        j_.key("nodes").begin_array().begin_object();
        j_.field("name", name).field("mesh", 0);
        if (layout_.grid) {  // grid coordinates -> positions
            j_.key("translation").begin_array();
            for (float o : layout_.grid->offset) j_.number(o);
            j_.end_array().key("scale").begin_array();
            for (int c = 0; c < 3; ++c) j_.number(layout_.grid->scale);
            j_.end_array();
        }
        j_.end_object().end_array();
    }

    void mesh(const std::string& name) {
        j_.key("meshes").begin_array().begin_object();
        j_.field("name", name);
        j_.key("primitives").begin_array();
        if (layout_.material_indices.empty()) {
            primitive(layout_.indices, 0);
        } else {  // one primitive per material, sharing the vertex accessors and targets
            for (size_t m = 0; m < layout_.material_indices.size(); ++m)
                if (layout_.material_indices[m] >= 0)
                    primitive(layout_.material_indices[m], int(m));
        }
        j_.end_array();  // primitives
        if (!layout_.targets.empty()) target_weights_and_names();
        j_.end_object().end_array();  // meshes
    }

    void primitive(int indices, int material) {
        j_.begin_object();
        j_.key("attributes").begin_object();
        j_.field("POSITION", layout_.position).field("NORMAL", layout_.normal);
        if (layout_.color >= 0) j_.field("COLOR_0", layout_.color);
        if (layout_.uv >= 0) j_.field("TEXCOORD_0", layout_.uv);
        j_.end_object();
        j_.field("indices", indices).field("material", material);
        if (!layout_.targets.empty()) {
            j_.key("targets").begin_array();
            for (auto [p, n] : layout_.targets)
                j_.begin_object().field("POSITION", p).field("NORMAL", n).end_object();
            j_.end_array();
        }
        j_.end_object();
    }

    void target_weights_and_names() {
        j_.key("weights").begin_array();
        for (size_t k = 0; k < layout_.targets.size(); ++k) j_.value(0);
        j_.end_array();
        j_.key("extras").begin_object().key("targetNames").begin_array();
        std::vector<std::string> taken;
        for (size_t k = 1; k < poses_.keyframe_count(); ++k) {
            taken.push_back(target_name(poses_, k, taken));
            j_.value(taken.back());
        }
        j_.end_array().end_object();
    }

    // The texture (index into images and textures) of material m, or -1.
    int texture_of(size_t m) const {
        if (layout_.uv < 0 || m >= layout_.material_images.size()) return -1;
        return layout_.material_images[m];
    }

    void material() {
        j_.key("materials").begin_array();
        if (!poses_.has_materials()) {
            material_object("keybake", poses_.base_color, texture_of(0));
        } else {
            for (size_t m = 0; m < poses_.materials.size(); ++m) {
                const Material& source = poses_.materials[m];
                std::string name = valid_utf8(source.name);
                if (name.empty()) name = "material_" + std::to_string(m);
                material_object(name, source.base_color, texture_of(m));
            }
        }
        j_.end_array();
        if (layout_.images.empty()) return;
        // Linear filtering with mipmaps, repeat: what exporters write for a character's map.
        j_.key("textures").begin_array();
        for (size_t i = 0; i < layout_.images.size(); ++i)
            j_.begin_object().field("sampler", 0).field("source", int(i)).end_object();
        j_.end_array();
        j_.key("samplers").begin_array().begin_object();
        j_.field("magFilter", 9729).field("minFilter", 9987);  // LINEAR, LINEAR_MIPMAP_LINEAR
        j_.field("wrapS", 10497).field("wrapT", 10497);        // REPEAT
        j_.end_object().end_array();
        j_.key("images").begin_array();
        for (const gltf::LayoutImage& image : layout_.images) {
            j_.begin_object();
            if (image.view >= 0)
                j_.field("bufferView", image.view).field("mimeType", image.mime);
            else
                j_.field("uri", image.uri);
            j_.end_object();
        }
        j_.end_array();
    }

    // One material: `source` (RGBA, the file's colour and opacity, e.g. MTL Kd and d) or,
    // without one, clay when there are neither vertex colours nor a texture and white
    // otherwise, so COLOR_0 and the texture show as they are (glTF multiplies them).
    void material_object(const std::string& name, const std::vector<float>& source, int texture) {
        double base = layout_.color >= 0 || texture >= 0 ? 1.0 : 0.8;
        const double rgba[4] = {
            source.empty() ? base : double(source[0]), source.empty() ? base : double(source[1]),
            source.empty() ? base : double(source[2]), source.empty() ? 1.0 : double(source[3])};
        j_.begin_object();
        j_.field("name", name);
        j_.key("pbrMetallicRoughness").begin_object();
        j_.key("baseColorFactor").begin_array();
        for (double c : rgba) j_.number(c);
        j_.end_array();
        if (texture >= 0)
            j_.key("baseColorTexture").begin_object().field("index", texture).end_object();
        j_.key("metallicFactor").number(0).key("roughnessFactor").number(0.8);
        j_.end_object();
        j_.field("doubleSided", true);
        if (rgba[3] < 1.0) j_.field("alphaMode", "BLEND");
        j_.end_object();
    }

    void animation() {
        j_.key("animations").begin_array().begin_object();
        j_.field("name", "bake");
        j_.key("channels").begin_array().begin_object();
        j_.field("sampler", 0);
        j_.key("target").begin_object().field("node", 0).field("path", "weights").end_object();
        j_.end_object().end_array();
        j_.key("samplers").begin_array().begin_object();
        j_.field("input", layout_.input).field("interpolation", layout_.interpolation);
        j_.field("output", layout_.output);
        j_.end_object().end_array();
        j_.end_object().end_array();
    }

    void accessors() {
        j_.key("accessors").begin_array();
        for (const gltf::Accessor& a : layout_.buffers.accessors()) accessor(a);
        j_.end_array();
    }

    void accessor(const gltf::Accessor& a) {
        j_.begin_object();
        if (a.view >= 0) j_.field("bufferView", a.view);
        j_.field("componentType", a.component);
        if (a.normalized) j_.field("normalized", true);
        j_.field("count", uint64_t(a.count)).field("type", a.type);
        if (!a.min.empty()) {
            j_.key("min").begin_array();
            for (double v : a.min) j_.number(v);
            j_.end_array().key("max").begin_array();
            for (double v : a.max) j_.number(v);
            j_.end_array();
        }
        if (a.sparse) {
            j_.key("sparse").begin_object().field("count", uint64_t(a.sparse->count));
            j_.key("indices").begin_object();
            j_.field("bufferView", a.sparse->indices_view);
            j_.field("componentType", a.sparse->index_type).end_object();
            j_.key("values").begin_object().field("bufferView", a.sparse->values_view);
            j_.end_object().end_object();
        }
        j_.end_object();
    }

    void buffer_views() {
        j_.key("bufferViews").begin_array();
        for (const gltf::View& v : layout_.buffers.views()) buffer_view(v);
        j_.end_array();
    }

    void buffer_view(const gltf::View& v) {
        j_.begin_object().field("buffer", v.buffer);
        j_.field("byteOffset", uint64_t(v.offset)).field("byteLength", uint64_t(v.length));
        if (v.stride) j_.field("byteStride", v.stride);
        if (v.target) j_.field("target", v.target);
        if (v.meshopt) {
            const MeshoptView& e = *v.meshopt;
            j_.key("extensions").begin_object().key(kMeshopt).begin_object();
            j_.field("buffer", 0).field("byteOffset", uint64_t(v.meshopt_offset));
            j_.field("byteLength", uint64_t(v.meshopt_length));
            j_.field("byteStride", uint64_t(e.stride)).field("count", uint64_t(e.count));
            j_.field("mode", meshopt_mode_name(e.mode));
            if (e.filter != MeshoptFilter::none) j_.field("filter", meshopt_filter_name(e.filter));
            j_.end_object().end_object();
        }
        j_.end_object();
    }

    void buffers() {
        j_.key("buffers").begin_array().begin_object();
        j_.field("byteLength", uint64_t(layout_.buffers.length()));
        if (!options_.binary) {
            std::string bin = std::filesystem::path(gltf_buffer_path(path_)).filename().string();
            j_.field("uri", uri_escape(bin));
        }
        j_.end_object();
        if (options_.compress) {  // what the views decode into; a viewer allocates it
            j_.begin_object().field("byteLength", uint64_t(layout_.buffers.fallback_length()));
            j_.key("extensions").begin_object().key(kMeshopt).begin_object();
            j_.field("fallback", true).end_object().end_object();
            j_.end_object();
        }
        j_.end_array();
    }

    const gltf::Layout& layout_;
    const PoseSet& poses_;
    const std::string& path_;
    const GltfOptions& options_;
    Json j_;
};

}  // namespace

std::string gltf_document(const gltf::Layout& layout, const PoseSet& poses, const std::string& path,
                          const GltfOptions& options) {
    return Document(layout, poses, path, options).json();
}

std::string gltf_pose_name(const PoseSet& poses, size_t k) {
    return k < poses.names.size() ? poses.names[k] : "pose " + std::to_string(k);
}

}  // namespace kb

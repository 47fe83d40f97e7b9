#include "core/pose_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace kb {

namespace {

// Texture coordinates are static like the faces: `got` (pose `name`) must equal `want` (pose
// `first`) within 1e-6, else InputError naming the first `element` (vertex, face corner)
// that differs. `kind`: "" or "per-corner ".
void check_same_uvs(const std::vector<float>& got, const std::vector<float>& want,
                    const std::string& kind, const char* element, const std::string& name,
                    const std::string& first) {
    if (got.empty() != want.empty())
        throw InputError(name +
                         (want.empty()
                              ? ": has " + kind + "texture coordinates, " + first + " has none"
                              : ": no " + kind + "texture coordinates, " + first + " has them") +
                         " (all poses must share them, as they share faces)");
    for (size_t i = 0; i < got.size(); ++i)
        if (!(std::fabs(got[i] - want[i]) <= 1e-6f)) {
            const size_t k = i / 2;
            char text[200];
            std::snprintf(
                text, sizeof text,
                ": texture coordinates of %s %zu (%.9g, %.9g) differ from (%.9g, %.9g) in ",
                element, k, double(got[2 * k]), double(got[2 * k + 1]), double(want[2 * k]),
                double(want[2 * k + 1]));
            throw InputError(name + text + first + " (all poses must share them)");
        }
}

// Materials are static like the faces: the same list (names, colours, textures) and the
// same material for every face, else InputError naming the pose.
void check_same_materials(const Mesh& mesh, const Mesh& set, const std::string& name,
                          const std::string& first) {
    const std::string tail = " (all poses must share them, as they share faces)";
    auto count = [](size_t n) {
        return n < 2 ? std::string("one material") : std::to_string(n) + " materials";
    };
    if (mesh.materials.size() != set.materials.size())
        throw InputError(name + ": " + count(mesh.materials.size()) + ", " + first + " has " +
                         count(set.materials.size()) + tail);
    for (size_t i = 0; i < mesh.materials.size(); ++i) {
        const Material &a = mesh.materials[i], &b = set.materials[i];
        if (a == b) continue;
        std::string what = a.name != b.name ? "is \"" + a.name + "\", not \"" + b.name + "\""
                           : a.texture != b.texture
                               ? "has the texture \"" + a.texture + "\", not \"" + b.texture + "\""
                               : "has another colour";
        throw InputError(name + ": material " + std::to_string(i) + " " + what + " as in " + first +
                         tail);
    }
    for (size_t f = 0; f < mesh.face_materials.size(); ++f)
        if (mesh.face_materials[f] != set.face_materials[f])
            throw InputError(name + ": face " + std::to_string(f) + " has material \"" +
                             mesh.materials[mesh.face_materials[f]].name + "\", \"" +
                             set.materials[set.face_materials[f]].name + "\" in " + first + tail);
}

}  // namespace

void check_same_topology(const Mesh& first, size_t first_vertices, const std::string& first_name,
                         const Mesh& mesh, const std::string& name) {
    if (mesh.vertex_count() != first_vertices)
        throw InputError(name + ": vertex count " + std::to_string(mesh.vertex_count()) + " vs " +
                         std::to_string(first_vertices) + " in " + first_name +
                         " (all poses must share vertices and faces)");
    if (std::string diff = face_difference(first, mesh); !diff.empty())
        throw InputError(name + ": " + diff + " from " + first_name +
                         " (all poses must share vertices and faces)");
    check_same_uvs(mesh.uvs, first.uvs, "", "vertex", name, first_name);
    check_same_uvs(mesh.corner_uvs, first.corner_uvs, "per-corner ", "face corner", name,
                   first_name);
    check_same_materials(mesh, first, name, first_name);
}

std::string add_pose(PoseSet& set, Mesh&& mesh, const std::string& name) {
    if (set.positions.empty()) {
        set.names.push_back(name);
        set.positions.push_back(std::move(mesh.positions));
        if (mesh.has_colors()) set.colors.push_back(std::move(mesh.colors));
        set.uvs = std::move(mesh.uvs);
        set.corner_uvs = std::move(mesh.corner_uvs);
        set.texture = std::move(mesh.texture);
        set.base_color = std::move(mesh.base_color);
        set.materials = std::move(mesh.materials);
        set.face_materials = std::move(mesh.face_materials);
        set.face_offsets = std::move(mesh.face_offsets);
        set.face_indices = std::move(mesh.face_indices);
        return {};
    }
    // The set's static parts, lent to a Mesh for the comparison and given back.
    Mesh shared;
    auto lend = [&] {
        shared.face_offsets.swap(set.face_offsets);
        shared.face_indices.swap(set.face_indices);
        shared.uvs.swap(set.uvs);
        shared.corner_uvs.swap(set.corner_uvs);
        shared.materials.swap(set.materials);
        shared.face_materials.swap(set.face_materials);
    };
    lend();
    try {
        check_same_topology(shared, set.vertex_count(), set.names.front(), mesh, name);
    } catch (...) {
        lend();
        throw;
    }
    lend();
    const std::string& first = set.names.front();

    // colors.size() == index exactly while every pose so far had colours.
    std::string warning;
    size_t index = set.positions.size();
    bool every_pose_had_colors = set.colors.size() == index;
    if (every_pose_had_colors && mesh.has_colors()) {
        set.colors.push_back(mesh.colors);
    } else if (every_pose_had_colors) {
        set.colors.truncate(1);
        warning = name + ": no vertex colours; using " + first + "'s colours for every frame";
    } else if (mesh.has_colors() && set.colors.empty()) {
        warning = name + ": vertex colours ignored (" + first + " has none)";
    }
    set.names.push_back(name);
    set.positions.push_back(mesh.positions);
    return warning;
}

void split_corner_uvs(PoseSet& set) {
    if (set.corner_uvs.empty()) return;
    const size_t m = set.vertex_count();
    std::vector<float> uvs(2 * m, 0.0f);
    std::vector<bool> used(m, false);
    // The split vertices of one input vertex form a chain: v -> its first copy -> ...
    std::vector<uint32_t> next(m, UINT32_MAX);
    std::vector<uint32_t> sources;
    for (size_t c = 0; c < set.face_indices.size(); ++c) {
        const uint32_t v = set.face_indices[c];
        const float u0 = set.corner_uvs[2 * c], u1 = set.corner_uvs[2 * c + 1];
        if (!used[v]) {  // the first corner of v keeps v
            used[v] = true;
            uvs[2 * v] = u0, uvs[2 * v + 1] = u1;
            continue;
        }
        uint32_t at = v;
        while (!(uvs[2 * at] == u0 && uvs[2 * at + 1] == u1)) {
            if (next[at] == UINT32_MAX) {  // a UV this vertex has not had: a new vertex
                if (m + sources.size() >= UINT32_MAX)
                    throw InputError(set.names.front() +
                                     ": too many vertices after splitting "
                                     "the texture coordinates");
                next[at] = uint32_t(m + sources.size());
                sources.push_back(v);
                uvs.insert(uvs.end(), {u0, u1});
                next.push_back(UINT32_MAX);
            }
            at = next[at];
        }
        set.face_indices[c] = at;
    }
    // The added vertices copy their originals in every pose.
    for (KeyArrays* arrays : {&set.positions, &set.colors}) {
        const size_t n = arrays == &set.positions ? 3 : 4;
        KeyArrays split;
        split.reserve(arrays->size(), arrays->length() + n * sources.size());
        std::vector<float> a;
        for (std::span<const float> key : *arrays) {
            a.assign(key.begin(), key.end());
            for (uint32_t v : sources)
                for (size_t k = 0; k < n; ++k) a.push_back(a[n * v + k]);
            split.push_back(a);
        }
        *arrays = std::move(split);
    }
    set.uvs = std::move(uvs);
    set.corner_uvs.clear();
    set.corner_uvs.shrink_to_fit();
    set.split_sources = std::move(sources);
}

void read_keyframe(const PoseSet& set, size_t k, std::span<float> positions,
                   std::span<float> colors) {
    if (set.source && k != 0) return set.source->read(k, positions, colors);
    std::ranges::copy(set.positions[k], positions.begin());  // a streamed set holds pose 0
    if (set.blends_colors()) std::ranges::copy(set.colors[k], colors.begin());
}

namespace {

class MemoryKeySource final : public KeySource {
public:
    explicit MemoryKeySource(PoseSet held) : held_(std::move(held)) {}
    void read(size_t k, std::span<float> positions, std::span<float> colors) const override {
        read_keyframe(held_, k, positions, colors);
    }

private:
    PoseSet held_;
};

}  // namespace

std::shared_ptr<const CountingKeySource> count_reads(PoseSet& set) {
    if (!set.source) return nullptr;
    auto counting = std::make_shared<const CountingKeySource>(set.source);
    set.source = counting;
    return counting;
}

PoseSet stream_from_memory(PoseSet held) {
    PoseSet set = held;  // the static parts, then pose 0 only
    set.positions.truncate(1);
    set.colors.truncate(held.has_colors() ? 1 : 0);
    set.streamed_keys = held.keyframe_count();
    set.streamed_colors_blend = held.blends_colors();
    set.source = std::make_shared<MemoryKeySource>(std::move(held));
    return set;
}

}  // namespace kb

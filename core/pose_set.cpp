#include "core/pose_set.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace kb {

std::string add_pose(PoseSet& set, Mesh&& mesh, const std::string& name) {
    if (set.positions.empty()) {
        set.names.push_back(name);
        set.positions.push_back(std::move(mesh.positions));
        if (mesh.has_colors()) set.colors.push_back(std::move(mesh.colors));
        set.uvs = std::move(mesh.uvs);
        set.texture = std::move(mesh.texture);
        set.face_offsets = std::move(mesh.face_offsets);
        set.face_indices = std::move(mesh.face_indices);
        return {};
    }
    const std::string& first = set.names.front();
    if (mesh.vertex_count() != set.vertex_count())
        throw InputError(name + ": vertex count " + std::to_string(mesh.vertex_count()) + " vs " +
                         std::to_string(set.vertex_count()) + " in " + first +
                         " (all poses must share vertices and faces)");
    Mesh shared;
    shared.face_offsets.swap(set.face_offsets);
    shared.face_indices.swap(set.face_indices);
    std::string diff = face_difference(shared, mesh);
    shared.face_offsets.swap(set.face_offsets);
    shared.face_indices.swap(set.face_indices);
    if (!diff.empty())
        throw InputError(name + ": " + diff + " from " + first +
                         " (all poses must share vertices and faces)");

    if (mesh.has_uvs() != set.has_uvs())
        throw InputError(name +
                         (mesh.has_uvs() ? ": has texture coordinates, " + first + " has none"
                                         : ": no texture coordinates, " + first + " has them") +
                         " (all poses must share them, as they share faces)");
    for (size_t i = 0; i < mesh.uvs.size(); ++i)
        if (!(std::fabs(mesh.uvs[i] - set.uvs[i]) <= 1e-6f)) {
            const size_t v = i / 2;
            char text[200];
            std::snprintf(text, sizeof text,
                          ": texture coordinates of vertex %zu (%.9g, %.9g) differ from (%.9g, "
                          "%.9g) in ",
                          v, double(mesh.uvs[2 * v]), double(mesh.uvs[2 * v + 1]),
                          double(set.uvs[2 * v]), double(set.uvs[2 * v + 1]));
            throw InputError(name + text + first + " (all poses must share them)");
        }

    // colors.size() == index exactly while every pose so far had colours.
    std::string warning;
    size_t index = set.positions.size();
    bool every_pose_had_colors = set.colors.size() == index;
    if (every_pose_had_colors && mesh.has_colors()) {
        set.colors.push_back(std::move(mesh.colors));
    } else if (every_pose_had_colors) {
        set.colors.resize(1);
        warning = name + ": no vertex colours; using " + first + "'s colours for every frame";
    } else if (mesh.has_colors() && set.colors.empty()) {
        warning = name + ": vertex colours ignored (" + first + " has none)";
    }
    set.names.push_back(name);
    set.positions.push_back(std::move(mesh.positions));
    return warning;
}

}  // namespace kb

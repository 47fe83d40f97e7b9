#pragma once
// What the glTF tests check the files against: poses of the procedural figure and the
// scheme evaluated in double, in glTF's axes.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pose_set.h"
#include "core/schemes.h"
#include "samples/figure/figure.h"

namespace kb::test {

inline const std::vector<Scheme> kAllSchemes = all_schemes();

// "poses/pose_00.ply", "poses/pose_01.ply", ...
inline std::string pose_name(size_t k) {
    std::string n = std::to_string(k);
    return "poses/pose_" + std::string(n.size() < 2 ? 2 - n.size() : 0, '0') + n + ".ply";
}

inline PoseSet figure_poses(int keyframes, size_t vertices, bool colors = true, bool z_up = false) {
    FigureOptions o;
    o.keyframes = keyframes;
    o.target_vertices = vertices;
    o.colors = colors;
    o.z_up = z_up;
    PoseSet set;
    std::vector<Mesh> meshes = make_figure_poses(o);
    for (size_t k = 0; k < meshes.size(); ++k) add_pose(set, std::move(meshes[k]), pose_name(k));
    return set;
}

// sum_k w_k(t) K_k in double, in glTF's axes (z_up: rotated -90° about X, as the writer
// does); *abs_sum (when set) gets sum_k |w_k(t)|.
inline std::vector<double> reference(const PoseSet& poses, Scheme s,
                                     const std::vector<double>& times, double t, bool z_up = false,
                                     double* abs_sum = nullptr) {
    std::vector<double> out(3 * poses.vertex_count(), 0.0);
    if (abs_sum) *abs_sum = 0;
    for (const KeyWeight& w : scheme_weights(s, times, t)) {
        if (abs_sum) *abs_sum += std::fabs(w.weight);
        for (size_t i = 0; i < out.size(); ++i) out[i] += w.weight * poses.positions[w.key][i];
    }
    if (z_up)
        for (size_t v = 0; v < poses.vertex_count(); ++v) {
            double y = out[3 * v + 1];
            out[3 * v + 1] = out[3 * v + 2];
            out[3 * v + 2] = -y;
        }
    return out;
}

// The diagonal of keyframe 0's box.
inline double diagonal(const PoseSet& poses) {
    return mesh_bounds(poses.positions[0].data(), poses.vertex_count()).diagonal();
}

inline double max_error(const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0;
    for (size_t i = 0; i < a.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]));
    return e;
}

}  // namespace kb::test

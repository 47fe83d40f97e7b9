#pragma once
// A procedural low-poly human posed by linear blend skinning: the kind of keyframe set the
// paper bakes (a rigged character exported once per pose). Used for the shipped sample,
// tests and benchmarks.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mesh.h"
#include "core/pose_set.h"

namespace kb {

struct FigureOptions {
    int keyframes = 11;             // number of poses
    size_t target_vertices = 1500;  // approximate vertex count (within ±15%), ~300 to 10M
    bool colors = true;             // per-vertex RGBA: skin, hair, shirt, belt, trousers, shoes
    bool z_up = false;              // Blender convention: Z up (rotated +90° about X from Y-up)
    // Per-vertex texture coordinates (the same in every pose): a cylindrical map about the
    // body's vertical axis, u around (0 at the back), v from the feet (0) to the head (1).
    bool uvs = false;
    enum class Motion { wave, walk } motion = Motion::wave;
};

// Poses of a figure about 1.8 units tall, Y up (unless z_up), feet on y = 0 in the rest
// pose, facing +Z; its right side is -X. Built from closed tubes (quads, triangle fans at
// the caps) wound counter-clockwise seen from outside; every vertex follows 1-2 bones.
// wave: the right arm rises, the forearm waves, the head turns and the weight shifts,
// starting and ending at rest. walk: one walk cycle in place, last pose = first.
// All poses share vertex count and faces; deterministic. Throws std::invalid_argument
// when keyframes < 1.
std::vector<kb::Mesh> make_figure_poses(const FigureOptions& options);

// A size x size RGB8 texture for the figure's UVs (rows top first): a checker of 16 x 16
// cells whose hue changes along u and brightness along v, so a render shows where each UV
// lands.
std::vector<uint8_t> make_figure_texture(int size);

// The same poses as one pose set (keyframes named "k0", "k1", …), for in-memory bakes.
PoseSet make_figure_pose_set(const FigureOptions& options);

}  // namespace kb

#pragma once
// The camera of a render: a perspective view framed once on bounds, so the character stays
// put over a whole sequence (or a whole orbit) and is never clipped. No GL in here.
#include <array>

#include "core/mesh.h"

namespace kb {

using Vec3 = std::array<double, 3>;
using Mat4 = std::array<float, 16>;  // column-major, as GL wants it

struct ViewSettings {
    bool z_up = false;          // Z-up poses (Blender): front is -Y; else Y-up, front is +Z
    double fov_deg = 35;        // vertical field of view
    double azimuth_deg = 0;     // about the up axis, from the front, counter-clockwise from above
    double elevation_deg = 10;  // above the horizontal
    double distance = 0;        // from the framed centre; <= 0: as close as framing allows
    double margin = 0.06;       // free fraction of the half-height (and half-width) at each side
};

// Where the camera sits relative to the framed centre: found once, reused for every frame.
// For a turntable the framed volume is a vertical cylinder around the bounds' centre axis,
// the same seen from every azimuth, so one framing holds for the whole orbit.
struct Framing {
    Vec3 centre{};
    double distance = 1;     // along the view direction
    double shift_right = 0;  // camera offset in its own plane, so the image is centred
    double shift_up = 0;
    double near_plane = 0.01, far_plane = 100;
    double aspect = 1;  // width / height
};

struct Camera {
    Mat4 view{};        // world -> view
    Mat4 projection{};  // view -> clip
    Vec3 eye{};
    Vec3 up{};  // the world's up axis in view coordinates (for the sky/ground light)
};

// Frames `bounds` (the union over every frame that will be drawn) for an image of
// `aspect` = width / height. orbit: frame the cylinder a turntable sweeps instead of the box.
Framing frame_bounds(const Bounds& bounds, const ViewSettings& view, double aspect, bool orbit);

// The camera of one image: the framing seen from the settings' azimuth plus `orbit_deg`.
Camera camera_for(const Framing& framing, const ViewSettings& view, double orbit_deg);

// Union of two bounds (an empty `into`, flagged by `first`, takes b as it is).
void grow_bounds(Bounds& into, const Bounds& b, bool& first);

}  // namespace kb

#pragma once
// keybake render's flags as parsed, and the plain functions that check them and build the
// renderer's job (cli/options.h says how these functions behave).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cli/options.h"
#include "core/pose_set.h"
#include "render/render_job.h"

namespace kb {

struct RenderFlags {
    std::vector<std::string> inputs;
    std::string ext;  // --ext: the pose type read from directories
    std::string output, contact_sheet;
    TimingSettings timing;
    std::string scheme = "bezier2";
    std::string device = "auto";
    int threads = 0;
    bool json = false, quiet = false;
    bool dry_run = false;        // print what would be read and written, write nothing
    bool skip_existing = false;  // keep frame images already there, render only the others
    bool no_texture = false;     // plain shading: neither texture coordinates nor texture

    int width = 1280, height = 720, samples = 4;
    std::string background = "#33373d";
    std::string shading = "smooth";
    bool wireframe = false;
    std::string up = "y";
    double fov = 35, azimuth = 0, elevation = 10, camera_distance = 0;
    int64_t turntable = 0;
    bool animate = false;
    double time = NAN;
    int pose = -1;
    int png_compression = 1;
    std::string png_filter = "none";
    int encode_threads = 0;
    std::string sheet_cell = "240x320";
    int sheet_columns = 0;
    std::string video_codec;  // empty: the container's default
    int crf = -1;             // < 0: the codec's default
    std::string label;        // --label TEXT
    std::string label_corner = "bottom-left";
    std::string html;  // --html review.html
    GivenFlags given;
};

// Everything about the job that can be known before a pose is read: output type, image,
// camera, style, turntable or still. Leaves poses, timeline, backend, range and labels for
// fit_render_to_poses. Throws InputError.
RenderJob plan_render(const RenderFlags& flags);

// Checks what needs the poses (--pose within the keyframes, --time within their times, the
// frame range, a single image for one frame) and fills in range and contact-sheet labels.
void fit_render_to_poses(RenderJob& job, const RenderFlags& flags, const PoseSet& poses,
                         const Timeline& timeline);

}  // namespace kb

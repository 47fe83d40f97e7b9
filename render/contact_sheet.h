#pragma once
// A contact sheet: every keyframe in a labelled grid, one image for review.
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/gl_scene.h"
#include "render/image.h"
#include "render/mesh_renderer.h"

namespace kb {

class GlThread;

struct ContactSheetSettings {
    int cell_width = 240, cell_height = 320;
    int columns = 0;  // <= 0: ceil(sqrt(p)), an about square grid
    int samples = 4;
};

struct ContactSheetLayout {
    int columns = 1, rows = 1;
    int pad = 4, label_height = 24;  // pixels
    int width = 0, height = 0;       // of the sheet
    // Top-left corner of cell k's image.
    int cell_x(int k, int cell_width) const { return pad + (k % columns) * (cell_width + pad); }
    int cell_y(int k, int cell_height) const {
        return pad + (k / columns) * (cell_height + label_height + pad);
    }
};
ContactSheetLayout contact_sheet_layout(int cells, const ContactSheetSettings& settings);

// Renders keyframe k of `poses` (its own positions and colours) into cell k, row by row,
// with labels[k] under it (UTF-8, drawn with the TrueType `font`, render/label_text.h; cut
// with "…" to the cell's width in the middle of what comes before its last space: the
// keyframe's time stays), all from one framing on the union of the keyframes'
// bounds. RGBA, transparent where the style's background is.
Image render_contact_sheet(GlThread& gl, const PoseSet& poses, const RenderMesh& mesh,
                           const std::vector<std::string>& labels, const ViewSettings& view,
                           const DrawStyle& style, const ContactSheetSettings& settings,
                           const std::string& font);

}  // namespace kb

#include "render/contact_sheet.h"

#include <cmath>
#include <cstring>

#include "render/label_text.h"

namespace kb {

ContactSheetLayout contact_sheet_layout(int cells, const ContactSheetSettings& s) {
    ContactSheetLayout l;
    l.columns = s.columns > 0 ? s.columns : int(std::ceil(std::sqrt(double(cells)) - 1e-9));
    if (l.columns < 1) l.columns = 1;
    if (l.columns > cells && cells > 0) l.columns = cells;
    l.rows = cells > 0 ? (cells + l.columns - 1) / l.columns : 1;
    l.width = l.pad + l.columns * (s.cell_width + l.pad);
    l.height = l.pad + l.rows * (s.cell_height + l.label_height + l.pad);
    return l;
}

Image render_contact_sheet(GlThread& gl, const PoseSet& poses, const RenderMesh& mesh,
                           const std::vector<std::string>& labels, const ViewSettings& view,
                           const DrawStyle& style, const ContactSheetSettings& s,
                           const std::string& font) {
    const int p = int(poses.keyframe_count());
    const size_t m = poses.vertex_count();
    ContactSheetLayout layout = contact_sheet_layout(p, s);

    // Keyframe k's positions and colours: in place in a held set, read one at a time from a
    // streamed one (twice: for the framing, then to draw).
    std::vector<float> positions(poses.streamed() ? poses.position_floats() : 0),
        colors(poses.streamed() ? poses.color_floats() : 0);
    auto key = [&](int k) -> std::pair<const float*, const float*> {
        if (!poses.streamed()) return {poses.positions[k].data(), poses.key_colors(size_t(k))};
        read_keyframe(poses, size_t(k), positions, colors);
        return {positions.data(), poses.frame_colors(colors.data())};
    };
    Bounds all;
    bool first = true;
    for (int k = 0; k < p; ++k) grow_bounds(all, mesh_bounds(key(k).first, m), first);
    Framing framing = frame_bounds(all, view, double(s.cell_width) / s.cell_height, false);
    Camera camera = camera_for(framing, view, 0);

    Image sheet(layout.width, layout.height, 4);
    uint8_t bg[4] = {0, 0, 0, 0};
    if (!style.transparent)
        for (int c = 0; c < 3; ++c) bg[c] = uint8_t(std::lround(style.background[c] * 255));
    if (!style.transparent) bg[3] = 255;
    for (size_t i = 0; i < sheet.pixels.size(); i += 4) std::memcpy(&sheet.pixels[i], bg, 4);
    float luma =
        0.3f * style.background[0] + 0.6f * style.background[1] + 0.1f * style.background[2];
    const float ink_light[4] = {0.88f, 0.88f, 0.9f, 1}, ink_dark[4] = {0.12f, 0.12f, 0.14f, 1},
                ink_grey[4] = {0.5f, 0.5f, 0.5f, 1};
    const float* ink = style.transparent ? ink_grey : luma > 0.5f ? ink_dark : ink_light;
    const TextPainter text(font);
    const int size = 15, ascent = text.ascent(size), descent = text.descent(size);

    MeshRenderer renderer(gl, mesh, s.cell_width, s.cell_height, s.samples);
    Image cell;
    for (int k = 0; k < p; ++k) {
        auto [key_positions, key_colors] = key(k);
        renderer.render(key_positions, key_colors, camera, style, cell);
        int x0 = layout.cell_x(k, s.cell_width), y0 = layout.cell_y(k, s.cell_height);
        for (int y = 0; y < s.cell_height; ++y)
            std::memcpy(sheet.at(x0, y0 + y), cell.at(0, y), size_t(s.cell_width) * 4);

        std::string label = k < int(labels.size()) ? labels[k] : std::to_string(k);
        // Too wide: the name is cut in its middle and the time after its last space kept
        // ("wa…01 t=0.20"), when that fits.
        const size_t space = label.rfind(' ');
        label = space != std::string::npos && space > 0
                    ? text.fit_middle(label.substr(0, space), size, s.cell_width - 4,
                                      label.substr(space))
                    : text.fit(label, size, s.cell_width - 4);
        int tx = x0 + (s.cell_width - text.width(label, size)) / 2;
        int baseline = y0 + s.cell_height + (layout.label_height - ascent - descent) / 2 + ascent;
        text.draw(sheet, tx, baseline, label, size, ink);
    }
    return sheet;
}

}  // namespace kb

#pragma once
// Draws one mesh topology at one image size: per-frame normals on the caller's thread,
// the GL draw and read back on the GL thread.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/pose_set.h"
#include "render/camera.h"
#include "render/gl_scene.h"
#include "render/image.h"

namespace kb {

class GlThread;

// What the renderer draws of a pose set, prepared once: triangles (from keyframe 0, so
// every frame has the same ones) and the polygon outlines for the wireframe.
struct RenderMesh {
    size_t vertex_count = 0;
    std::vector<uint32_t> triangles;  // 3 per triangle
    std::vector<uint32_t> edges;      // 2 per edge
    // The first `closed_triangles` triangles make up the closed, outward-wound parts of the
    // mesh (see closed_outward_triangles): their back faces are never seen from outside, so
    // they are drawn with back faces culled, which llvmpipe rasterises in ~60 % of the time
    // for the same image. The rest (open or inside-out parts) are drawn two-sided.
    size_t closed_triangles = 0;
    // Texture coordinates (#V by 2, v up as in the pose files) and the base colour texture
    // (RGBA8, top row first) when the character has them: drawn multiplied with the vertex
    // colours (docs/appearance.md). Empty: plain shading.
    std::vector<float> uvs;
    Image texture;
    // Several materials (poses.materials): the triangles grouped by material (each group's
    // closed ones first), one part per group and culling (closed_triangles is then 0), and
    // each material's colour (linear RGB: the MTL's Kd, white without) and texture (set by
    // the caller; empty: none).
    struct Part {
        size_t first = 0, count = 0;  // indices into `triangles`
        bool culled = false;
        uint32_t material = 0;
    };
    std::vector<Part> parts;
    struct Material {
        float color[3] = {1, 1, 1};
        Image texture;
    };
    std::vector<Material> materials;
};
// cull: false draws every triangle two-sided (closed_triangles = 0).
RenderMesh prepare_render_mesh(const PoseSet& poses, bool cull = true);

// Marks the triangles (3 indices each) of the vertex-connected parts that are closed and
// wound counter-clockwise seen from outside: every directed edge of the part appears once
// and its reverse once (a closed, consistently oriented, edge-manifold surface), no triangle
// repeats a corner, and its signed volume at `positions` is positive. From outside such a
// surface only front faces are ever visible.
std::vector<bool> closed_outward_triangles(const float* positions, size_t vertex_count,
                                           const std::vector<uint32_t>& triangles);

// The distinct undirected edges of CSR polygons (consecutive corners, closing edge
// included), each as (smaller, larger) index, sorted. Edges of repeated corners are dropped.
std::vector<uint32_t> polygon_edges(const std::vector<uint32_t>& face_offsets,
                                    const std::vector<uint32_t>& face_indices);

class MeshRenderer {
public:
    MeshRenderer(GlThread& gl, const RenderMesh& mesh, int width, int height, int samples);
    ~MeshRenderer();
    MeshRenderer(const MeshRenderer&) = delete;
    MeshRenderer& operator=(const MeshRenderer&) = delete;

    // positions #V by 3; colors #V by 4 or null (clay). The result is RGBA, top row first.
    void render(const float* positions, const float* colors, const Camera& camera,
                const DrawStyle& style, Image& out);
    int samples() const { return samples_; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    GlThread& gl_;
    const RenderMesh& mesh_;
    std::unique_ptr<GlScene> scene_;
    std::vector<float> normals_;
    int width_, height_, samples_ = 1;
};

}  // namespace kb

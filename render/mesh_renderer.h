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
};
RenderMesh prepare_render_mesh(const PoseSet& poses);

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

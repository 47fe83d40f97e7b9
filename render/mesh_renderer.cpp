#include "render/mesh_renderer.h"

#include <algorithm>

#include "core/normals.h"
#include "core/triangulate.h"
#include "render/gl_thread.h"

namespace kb {

RenderMesh prepare_render_mesh(const PoseSet& poses) {
    RenderMesh m;
    m.vertex_count = poses.vertex_count();
    m.triangles = triangulate(poses.positions[0].data(), m.vertex_count, poses.face_offsets,
                              poses.face_indices);
    m.edges = polygon_edges(poses.face_offsets, poses.face_indices);
    return m;
}

std::vector<uint32_t> polygon_edges(const std::vector<uint32_t>& face_offsets,
                                    const std::vector<uint32_t>& face_indices) {
    std::vector<uint64_t> keys;
    keys.reserve(face_indices.size());
    for (size_t f = 0; f + 1 < face_offsets.size(); ++f) {
        uint32_t begin = face_offsets[f], end = face_offsets[f + 1];
        if (end - begin < 2) continue;
        for (uint32_t i = begin; i < end; ++i) {
            uint32_t a = face_indices[i], b = face_indices[i + 1 < end ? i + 1 : begin];
            if (a == b) continue;
            keys.push_back(uint64_t(std::min(a, b)) << 32 | std::max(a, b));
        }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<uint32_t> edges;
    edges.reserve(2 * keys.size());
    for (uint64_t k : keys) {
        edges.push_back(uint32_t(k >> 32));
        edges.push_back(uint32_t(k));
    }
    return edges;
}

MeshRenderer::MeshRenderer(GlThread& gl, const RenderMesh& mesh, int width, int height, int samples)
    : gl_(gl), mesh_(mesh), normals_(3 * mesh.vertex_count), width_(width), height_(height) {
    gl_.run([&] {
        scene_ = std::make_unique<GlScene>(gl_.context(), mesh_.vertex_count, mesh_.triangles,
                                           mesh_.edges, width, height, samples);
        samples_ = scene_->samples();
    });
}

MeshRenderer::~MeshRenderer() {
    try {
        gl_.run([&] { scene_.reset(); });
    } catch (...) {
    }
}

void MeshRenderer::render(const float* positions, const float* colors, const Camera& camera,
                          const DrawStyle& style, Image& out) {
    if (!style.flat)
        vertex_normals(positions, mesh_.vertex_count, mesh_.triangles.data(),
                       mesh_.triangles.size() / 3, normals_.data());
    gl_.run([&] {
        scene_->draw(positions, normals_.data(), colors, camera, style);
        scene_->read(out, style.transparent);
    });
}

}  // namespace kb

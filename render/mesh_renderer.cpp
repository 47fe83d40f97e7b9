#include "render/mesh_renderer.h"

#include <algorithm>

#include "core/normals.h"
#include "core/triangulate.h"
#include "render/gl_thread.h"

namespace kb {

namespace {

// Several materials: each material's faces triangulated alone (a face's triangles depend
// only on it), in material order, into m.triangles, split into parts by culling.
void prepare_material_parts(const PoseSet& poses, bool cull, RenderMesh& m) {
    std::vector<std::vector<uint32_t>> groups(poses.materials.size());
    std::vector<uint32_t> offsets, indices;
    for (size_t mat = 0; mat < groups.size(); ++mat) {
        offsets.assign(1, 0);
        indices.clear();
        for (size_t f = 0; f < poses.face_count(); ++f) {
            if (poses.face_materials[f] != mat) continue;
            indices.insert(indices.end(), poses.face_indices.begin() + poses.face_offsets[f],
                           poses.face_indices.begin() + poses.face_offsets[f + 1]);
            offsets.push_back(uint32_t(indices.size()));
        }
        groups[mat] = triangulate(poses.positions[0].data(), m.vertex_count, offsets, indices);
        m.triangles.insert(m.triangles.end(), groups[mat].begin(), groups[mat].end());
    }
    std::vector<bool> closed =
        cull ? closed_outward_triangles(poses.positions[0].data(), m.vertex_count, m.triangles)
             : std::vector<bool>(m.triangles.size() / 3, false);
    std::vector<uint32_t> sorted;
    sorted.reserve(m.triangles.size());
    size_t t0 = 0;  // the group's first triangle in m.triangles
    for (size_t mat = 0; mat < groups.size(); ++mat) {
        const size_t n = groups[mat].size() / 3;
        for (int pass = 0; pass < 2; ++pass) {
            RenderMesh::Part part;
            part.first = sorted.size();
            part.culled = pass == 0;
            part.material = uint32_t(mat);
            for (size_t t = t0; t < t0 + n; ++t)
                if (closed[t] == (pass == 0))
                    sorted.insert(sorted.end(), &m.triangles[3 * t], &m.triangles[3 * t] + 3);
            part.count = sorted.size() - part.first;
            if (part.count > 0) m.parts.push_back(part);
        }
        t0 += n;
    }
    m.triangles = std::move(sorted);
    m.materials.resize(poses.materials.size());
    for (size_t mat = 0; mat < poses.materials.size(); ++mat) {
        const std::vector<float>& c = poses.materials[mat].base_color;
        if (c.size() >= 3)
            for (int k = 0; k < 3; ++k) m.materials[mat].color[k] = c[size_t(k)];
    }
}

}  // namespace

RenderMesh prepare_render_mesh(const PoseSet& poses, bool cull) {
    RenderMesh m;
    if (poses.has_materials()) {
        m.vertex_count = poses.vertex_count();
        m.edges = polygon_edges(poses.face_offsets, poses.face_indices);
        m.uvs = poses.uvs;
        prepare_material_parts(poses, cull, m);
        return m;
    }
    m.vertex_count = poses.vertex_count();
    m.triangles = triangulate(poses.positions[0].data(), m.vertex_count, poses.face_offsets,
                              poses.face_indices);
    m.edges = polygon_edges(poses.face_offsets, poses.face_indices);
    m.uvs = poses.uvs;
    if (!cull || m.triangles.empty()) return m;
    // Closed parts first, each group in its original order.
    std::vector<bool> closed =
        closed_outward_triangles(poses.positions[0].data(), m.vertex_count, m.triangles);
    std::vector<uint32_t> sorted;
    sorted.reserve(m.triangles.size());
    for (int pass = 0; pass < 2; ++pass)
        for (size_t t = 0; t < closed.size(); ++t)
            if (closed[t] == (pass == 0))
                sorted.insert(sorted.end(), &m.triangles[3 * t], &m.triangles[3 * t] + 3);
    m.closed_triangles = size_t(std::count(closed.begin(), closed.end(), true));
    m.triangles = std::move(sorted);
    return m;
}

namespace {

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

}  // namespace

std::vector<bool> closed_outward_triangles(const float* positions, size_t vertex_count,
                                           const std::vector<uint32_t>& triangles) {
    const size_t n = triangles.size() / 3;
    // Every directed edge, sorted: (a, b) must occur once and (b, a) once.
    std::vector<uint64_t> edges(3 * n);
    for (size_t t = 0; t < n; ++t)
        for (int c = 0; c < 3; ++c)
            edges[3 * t + c] =
                uint64_t(triangles[3 * t + c]) << 32 | triangles[3 * t + (c + 1) % 3];
    std::sort(edges.begin(), edges.end());
    auto count = [&](uint64_t e) {
        auto range = std::equal_range(edges.begin(), edges.end(), e);
        return range.second - range.first;
    };
    // Parts: vertices joined by triangle edges.
    std::vector<uint32_t> parent(vertex_count);
    for (size_t v = 0; v < vertex_count; ++v) parent[v] = uint32_t(v);
    for (size_t t = 0; t < n; ++t)
        for (int c = 1; c < 3; ++c) {
            uint32_t a = find_root(parent, triangles[3 * t]);
            uint32_t b = find_root(parent, triangles[3 * t + c]);
            if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
    std::vector<double> volume(vertex_count, 0.0);  // per part root: 6 x signed volume
    std::vector<bool> open(vertex_count, false);    // per part root
    for (size_t t = 0; t < n; ++t) {
        const uint32_t* tri = &triangles[3 * t];
        uint32_t root = find_root(parent, tri[0]);
        bool bad = tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0];
        for (int c = 0; c < 3 && !bad; ++c) {
            uint32_t a = tri[c], b = tri[(c + 1) % 3];
            bad = count(uint64_t(a) << 32 | b) != 1 || count(uint64_t(b) << 32 | a) != 1;
        }
        if (bad) open[root] = true;
        const float *p = positions + 3 * size_t(tri[0]), *q = positions + 3 * size_t(tri[1]),
                    *r = positions + 3 * size_t(tri[2]);
        volume[root] += double(p[0]) * (double(q[1]) * r[2] - double(q[2]) * r[1]) +
                        double(p[1]) * (double(q[2]) * r[0] - double(q[0]) * r[2]) +
                        double(p[2]) * (double(q[0]) * r[1] - double(q[1]) * r[0]);
    }
    std::vector<bool> closed(n);
    for (size_t t = 0; t < n; ++t) {
        uint32_t root = find_root(parent, triangles[3 * t]);
        closed[t] = !open[root] && volume[root] > 0;
    }
    return closed;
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
        scene_ =
            std::make_unique<GlScene>(gl_.context(), mesh_.vertex_count, mesh_.triangles,
                                      mesh_.edges, width, height, samples, mesh_.closed_triangles);
        if (!mesh_.uvs.empty() && !mesh_.texture.pixels.empty())
            scene_->set_texture(mesh_.uvs.data(), mesh_.texture);
        if (!mesh_.parts.empty()) {
            std::vector<int> textures;
            bool uvs_set = false;
            for (const RenderMesh::Material& m : mesh_.materials) {
                textures.push_back(-1);
                if (mesh_.uvs.empty() || m.texture.pixels.empty()) continue;
                if (!uvs_set) scene_->set_uvs(mesh_.uvs.data()), uvs_set = true;
                textures.back() = scene_->add_texture(m.texture);
            }
            std::vector<DrawPart> parts;
            for (const RenderMesh::Part& p : mesh_.parts) {
                DrawPart d;
                d.first = p.first;
                d.count = p.count;
                d.culled = p.culled;
                const RenderMesh::Material& m = mesh_.materials[p.material];
                std::copy(m.color, m.color + 3, d.color);
                d.texture = textures[p.material];
                parts.push_back(d);
            }
            scene_->set_parts(std::move(parts));
        }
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

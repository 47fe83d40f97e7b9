#pragma once
// The GL side of a render: shaders, the mesh's buffers, a (multisampled) framebuffer, one
// draw and the read back. Every call must come from the thread where the GlContext is
// current.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "render/camera.h"
#include "render/image.h"

namespace kb {

class GlContext;

struct DrawStyle {
    bool flat = false;       // facet normals from screen derivatives, not the vertex normals
    bool wireframe = false;  // the polygon edges drawn over the shaded surface
    bool transparent = false;
    float background[3] = {0.18f, 0.19f, 0.21f};  // sRGB, when not transparent
    float clay[3] = {0.78f, 0.74f, 0.70f};        // sRGB surface colour without vertex colours
    float wire[3] = {0.06f, 0.06f, 0.08f};
};

// Several materials: one range of the triangles each (indices [first, first + count)),
// drawn culled or two-sided, with the material's colour (linear RGB, multiplied with the
// vertex colours) and texture (an add_texture index, or -1).
struct DrawPart {
    size_t first = 0, count = 0;
    bool culled = false;
    float color[3] = {1, 1, 1};
    int texture = -1;
};

class GlScene {
public:
    // triangles: 3 indices each; edges: 2 indices each (the polygon outlines, for the
    // wireframe). samples: multisample count (1: none), clamped to what GL offers. The
    // first `culled_triangles` triangles are drawn with back faces culled (the closed parts
    // of RenderMesh), the rest two-sided.
    GlScene(const GlContext& context, size_t vertex_count, const std::vector<uint32_t>& triangles,
            const std::vector<uint32_t>& edges, int width, int height, int samples,
            size_t culled_triangles = 0);
    ~GlScene();
    GlScene(const GlScene&) = delete;
    GlScene& operator=(const GlScene&) = delete;

    int samples() const { return samples_; }  // as the framebuffer was made

    // positions, normals: #V by 3 (normals unused when style.flat); colors: #V by 4 in
    // [0, 1], or null for the clay colour.
    // Draws with a base colour texture from now on: `uvs` #V by 2 (v up, as the pose files
    // have them), `image` RGBA8 or RGB8, top row first. Uploaded once as an sRGB texture with
    // mipmaps (sampling decodes to linear light), multiplied with the vertex colours.
    void set_texture(const float* uvs, const Image& image);
    // Several materials: the texture coordinates (when any material has a texture), each
    // texture uploaded as set_texture does (returns its index), and the parts drawn instead of
    // the triangles' culled and two-sided ranges.
    void set_uvs(const float* uvs);
    int add_texture(const Image& image);
    void set_parts(std::vector<DrawPart> parts) { parts_ = std::move(parts); }

    void draw(const float* positions, const float* normals, const float* colors,
              const Camera& camera, const DrawStyle& style);
    // The last draw as RGBA, top row first. With a transparent background the colours are
    // un-premultiplied (straight alpha, as PNG stores it).
    void read(Image& image, bool transparent);

private:
    static void upload_texture(unsigned texture, const Image& image);  // sRGB, mipmapped
    unsigned program_ = 0, vao_ = 0, buffers_[6] = {};  // positions normals colors tris edges uvs
    unsigned texture_ = 0;
    std::vector<unsigned> textures_;  // add_texture's
    std::vector<DrawPart> parts_;
    int u_textured_ = -1, u_texture_ = -1, u_base_ = -1;
    unsigned fbo_ = 0, resolve_fbo_ = 0, renderbuffers_[3] = {};
    int width_, height_, samples_ = 1;
    size_t vertex_count_, triangle_indices_, culled_indices_, edge_indices_;
    int u_mvp_ = -1, u_view_ = -1, u_flat_ = -1, u_mode_ = -1, u_up_ = -1, u_wire_ = -1;
};

}  // namespace kb

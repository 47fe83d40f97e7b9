#include "render/gl_scene.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/error.h"
#include "render/gl.h"
#include "render/gl_context.h"

namespace kb {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_mvp;
uniform mat4 u_view;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_color;
out vec2 v_uv;
void main() {
    v_position = (u_view * vec4(a_position, 1.0)).xyz;
    v_normal = mat3(u_view) * a_normal;
    v_color = a_color.rgb;
    v_uv = vec2(a_uv.x, 1.0 - a_uv.y);  // the image's top row is t = 0
    gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

// Lights ride with the camera (as in most mesh viewers), so a turntable shows every side
// lit the same way: a warm key from the upper left, a cool fill from the right, a rim from
// behind and a sky/ground ambient. Lighting is done in linear light.
const char* kFragmentShader = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in vec3 v_color;
in vec2 v_uv;
uniform sampler2D u_texture;  // sRGB: texture() returns linear light
uniform int u_textured;
uniform vec3 u_base;  // the material's colour, linear (several materials; else white)
uniform int u_flat;
uniform int u_mode;
uniform vec3 u_up;
uniform vec3 u_wire;
out vec4 o_color;
void main() {
    if (u_mode == 1) {
        o_color = vec4(u_wire, 1.0);
        return;
    }
    vec3 V = normalize(-v_position);
    vec3 N;
    if (u_flat == 1) {
        N = normalize(cross(dFdx(v_position), dFdy(v_position)));
        if (dot(N, V) < 0.0) N = -N;
    } else {
        N = normalize(v_normal);
        if (!gl_FrontFacing) N = -N;
    }
    vec3 albedo = pow(clamp(v_color, 0.0, 1.0), vec3(2.2));
    if (u_textured == 1) albedo *= texture(u_texture, v_uv).rgb;
    albedo *= u_base;
    vec3 key = normalize(vec3(-0.45, 0.62, 0.64));
    vec3 fill = normalize(vec3(0.75, 0.05, 0.45));
    vec3 rim = normalize(vec3(0.15, 0.55, -0.82));
    float hemi = 0.5 + 0.5 * dot(N, u_up);
    vec3 light = mix(vec3(0.07, 0.065, 0.06), vec3(0.17, 0.18, 0.21), hemi);
    light += vec3(1.00, 0.96, 0.90) * 0.95 * max(dot(N, key), 0.0);
    light += vec3(0.78, 0.85, 1.00) * 0.30 * max(dot(N, fill), 0.0);
    light += vec3(1.00, 1.00, 1.00) * 0.30 * max(dot(N, rim), 0.0);
    vec3 H = normalize(key + V);
    float spec = dot(N, key) > 0.0 ? 0.10 * pow(max(dot(N, H), 0.0), 32.0) : 0.0;
    vec3 c = albedo * light + vec3(spec);
    o_color = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
)";

unsigned compile(GLenum type, const char* source) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw UnavailableError(std::string("OpenGL shader does not compile: ") + log);
    }
    return s;
}

// a x b for column-major 4x4 matrices.
Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k)
            for (int i = 0; i < 4; ++i) r[c * 4 + i] += a[k * 4 + i] * b[c * 4 + k];
    return r;
}

}  // namespace

GlScene::GlScene(const GlContext& context, size_t vertex_count,
                 const std::vector<uint32_t>& triangles, const std::vector<uint32_t>& edges,
                 int width, int height, int samples, size_t culled_triangles)
    : width_(width),
      height_(height),
      vertex_count_(vertex_count),
      triangle_indices_(triangles.size()),
      culled_indices_(std::min(3 * culled_triangles, triangles.size())),
      edge_indices_(edges.size()) {
    if (width > context.max_size() || height > context.max_size())
        throw InputError("--width/--height " + std::to_string(width) + "x" +
                         std::to_string(height) + ": larger than this OpenGL's limit of " +
                         std::to_string(context.max_size()));
    GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glLinkProgram(program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) throw UnavailableError("OpenGL shader program does not link");
    u_mvp_ = glGetUniformLocation(program_, "u_mvp");
    u_view_ = glGetUniformLocation(program_, "u_view");
    u_flat_ = glGetUniformLocation(program_, "u_flat");
    u_mode_ = glGetUniformLocation(program_, "u_mode");
    u_up_ = glGetUniformLocation(program_, "u_up");
    u_wire_ = glGetUniformLocation(program_, "u_wire");
    u_textured_ = glGetUniformLocation(program_, "u_textured");
    u_texture_ = glGetUniformLocation(program_, "u_texture");
    u_base_ = glGetUniformLocation(program_, "u_base");

    glGenVertexArrays(1, &vao_);
    glBindVertexArray(vao_);
    glGenBuffers(6, buffers_);
    const int widths[3] = {3, 3, 4};
    for (int a = 0; a < 3; ++a) {
        glBindBuffer(GL_ARRAY_BUFFER, buffers_[a]);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertex_count * widths[a] * sizeof(float)), nullptr,
                     GL_STREAM_DRAW);
        glVertexAttribPointer(a, widths[a], GL_FLOAT, GL_FALSE, 0, nullptr);
    }
    glEnableVertexAttribArray(0);
    // The element binding is VAO state: the edges are bound only for the wireframe pass.
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[4]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(edges.size() * 4), edges.data(),
                 GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[3]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(triangles.size() * 4), triangles.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);

    // Colour + depth renderbuffers (multisampled when asked), resolved into a plain one.
    samples_ = std::clamp(samples, 1, context.max_samples());
    glGenRenderbuffers(3, renderbuffers_);
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[0]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_ > 1 ? samples_ : 0, GL_RGBA8, width,
                                     height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              renderbuffers_[0]);
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[1]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_ > 1 ? samples_ : 0,
                                     GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              renderbuffers_[1]);
    if (samples_ > 1) {
        glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[0]);
        glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &samples_);
        samples_ = std::max(samples_, 1);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw UnavailableError("OpenGL framebuffer of " + std::to_string(width) + "x" +
                               std::to_string(height) + " is not complete");
    if (samples_ > 1) {
        glGenFramebuffers(1, &resolve_fbo_);
        glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
        glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[2]);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  renderbuffers_[2]);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw UnavailableError("OpenGL resolve framebuffer is not complete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, width, height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    // The projection flips y so rows come back top first; that mirrors the winding.
    glFrontFace(GL_CW);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
}

GlScene::~GlScene() {
    glDeleteFramebuffers(1, &fbo_);
    if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
    glDeleteRenderbuffers(3, renderbuffers_);
    glDeleteBuffers(6, buffers_);
    if (texture_) glDeleteTextures(1, &texture_);
    if (!textures_.empty()) glDeleteTextures(GLsizei(textures_.size()), textures_.data());
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
}

void GlScene::set_uvs(const float* uvs) {
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, buffers_[5]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertex_count_ * 2 * sizeof(float)), uvs,
                 GL_STATIC_DRAW);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(3);
    glBindVertexArray(0);
}

int GlScene::add_texture(const Image& image) {
    unsigned t = 0;
    glGenTextures(1, &t);
    textures_.push_back(t);
    upload_texture(t, image);
    return int(textures_.size() - 1);
}

void GlScene::set_texture(const float* uvs, const Image& image) {
    set_uvs(uvs);
    if (!texture_) glGenTextures(1, &texture_);
    upload_texture(texture_, image);
}

void GlScene::upload_texture(unsigned texture, const Image& image) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const bool rgba = image.channels == 4;
    glTexImage2D(GL_TEXTURE_2D, 0, rgba ? GL_SRGB8_ALPHA8 : GL_SRGB8, image.width, image.height, 0,
                 rgba ? GL_RGBA : GL_RGB, GL_UNSIGNED_BYTE, image.pixels.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
}

void GlScene::draw(const float* positions, const float* normals, const float* colors,
                   const Camera& camera, const DrawStyle& style) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    if (style.transparent)
        glClearColor(0, 0, 0, 0);
    else
        glClearColor(style.background[0], style.background[1], style.background[2], 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    glBindVertexArray(vao_);
    auto upload = [&](int a, const float* data, int width) {
        glBindBuffer(GL_ARRAY_BUFFER, buffers_[a]);
        glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(vertex_count_ * width * sizeof(float)),
                        data);
    };
    upload(0, positions, 3);
    if (!style.flat && normals) {
        upload(1, normals, 3);
        glEnableVertexAttribArray(1);
    } else {
        glDisableVertexAttribArray(1);
        glVertexAttrib3f(1, 0, 0, 1);
    }
    if (colors) {
        upload(2, colors, 4);
        glEnableVertexAttribArray(2);
    } else {
        glDisableVertexAttribArray(2);
        glVertexAttrib4f(2, style.clay[0], style.clay[1], style.clay[2], 1);
    }

    Mat4 flip{};
    flip[0] = 1;
    flip[5] = -1;
    flip[10] = 1;
    flip[15] = 1;
    Mat4 mvp = multiply(flip, multiply(camera.projection, camera.view));
    glUseProgram(program_);
    glUniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());
    glUniformMatrix4fv(u_view_, 1, GL_FALSE, camera.view.data());
    glUniform1i(u_flat_, style.flat ? 1 : 0);
    glUniform1i(u_mode_, 0);
    glUniform3f(u_up_, float(camera.up[0]), float(camera.up[1]), float(camera.up[2]));
    glUniform3f(u_wire_, style.wire[0], style.wire[1], style.wire[2]);
    glUniform1i(u_textured_, texture_ ? 1 : 0);
    glUniform1i(u_texture_, 0);
    glUniform3f(u_base_, 1, 1, 1);
    if (texture_) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, texture_);
    }

    if (style.wireframe) {
        // Surface pushed back a little so the edges drawn on it win the depth test.
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 1.0f);
    }
    for (const DrawPart& part : parts_) {  // several materials
        if (part.count == 0) continue;
        const bool textured = part.texture >= 0 && size_t(part.texture) < textures_.size();
        glUniform1i(u_textured_, textured ? 1 : 0);
        glUniform3f(u_base_, part.color[0], part.color[1], part.color[2]);
        if (textured) {
            glActiveTexture(GL_TEXTURE0);
            glBindTexture(GL_TEXTURE_2D, textures_[size_t(part.texture)]);
        }
        if (part.culled) {
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
        }
        glDrawElements(GL_TRIANGLES, GLsizei(part.count), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(part.first * sizeof(uint32_t)));
        if (part.culled) glDisable(GL_CULL_FACE);
    }
    if (parts_.empty() && culled_indices_ > 0) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        glDrawElements(GL_TRIANGLES, GLsizei(culled_indices_), GL_UNSIGNED_INT, nullptr);
        glDisable(GL_CULL_FACE);
    }
    if (parts_.empty() && triangle_indices_ > culled_indices_)
        glDrawElements(GL_TRIANGLES, GLsizei(triangle_indices_ - culled_indices_), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(culled_indices_ * sizeof(uint32_t)));
    if (style.wireframe) {
        glDisable(GL_POLYGON_OFFSET_FILL);
        glUniform1i(u_mode_, 1);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[4]);
        glDrawElements(GL_LINES, GLsizei(edge_indices_), GL_UNSIGNED_INT, nullptr);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[3]);
    }
    glBindVertexArray(0);
}

void GlScene::read(Image& image, bool transparent) {
    if (image.width != width_ || image.height != height_ || image.channels != 4)
        image = Image(width_, height_, 4);
    if (samples_ > 1) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
        glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    } else {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    }
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
    if (glGetError() != GL_NO_ERROR) throw std::runtime_error("OpenGL error reading the image");
    if (!transparent) return;
    // Edges resolved against a (0,0,0,0) background hold premultiplied colour.
    uint8_t* p = image.pixels.data();
    for (size_t i = 0, n = size_t(width_) * height_; i < n; ++i, p += 4) {
        unsigned a = p[3];
        if (a == 0 || a == 255) continue;
        for (int c = 0; c < 3; ++c) p[c] = uint8_t(std::min(255u, (p[c] * 255u + a / 2) / a));
    }
}

}  // namespace kb

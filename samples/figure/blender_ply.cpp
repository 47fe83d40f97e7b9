#include "samples/figure/blender_ply.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace kb {

namespace {

// Little-endian byte output, independent of the host's byte order.
class Buffer {
public:
    void u8(uint8_t v) { bytes_.push_back(char(v)); }
    void u32(uint32_t v) {
        for (int i = 0; i < 4; ++i) bytes_.push_back(char((v >> (8 * i)) & 0xff));
    }
    void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
    void text(const std::string& s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }
    size_t size() const { return bytes_.size(); }
    void flush_to(std::ofstream& out) {
        out.write(bytes_.data(), std::streamsize(bytes_.size()));
        bytes_.clear();
    }

private:
    std::vector<char> bytes_;
};

// Area-weighted vertex normals: the sum of the (Newell) face normals around each vertex.
std::vector<float> vertex_normals(const kb::Mesh& mesh) {
    std::vector<double> sum(3 * mesh.vertex_count(), 0.0);
    const float* p = mesh.positions.data();
    for (size_t f = 0; f < mesh.face_count(); ++f) {
        uint32_t begin = mesh.face_offsets[f], end = mesh.face_offsets[f + 1];
        double n[3] = {0, 0, 0};
        for (uint32_t i = begin; i < end; ++i) {
            const float* a = p + 3 * mesh.face_indices[i];
            const float* b = p + 3 * mesh.face_indices[i + 1 < end ? i + 1 : begin];
            n[0] += (double(a[1]) - b[1]) * (double(a[2]) + b[2]);
            n[1] += (double(a[2]) - b[2]) * (double(a[0]) + b[0]);
            n[2] += (double(a[0]) - b[0]) * (double(a[1]) + b[1]);
        }
        for (uint32_t i = begin; i < end; ++i)
            for (int c = 0; c < 3; ++c) sum[3 * mesh.face_indices[i] + c] += n[c];
    }
    std::vector<float> normals(sum.size(), 0.0f);
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        double len = std::sqrt(sum[3 * v] * sum[3 * v] + sum[3 * v + 1] * sum[3 * v + 1] +
                               sum[3 * v + 2] * sum[3 * v + 2]);
        if (len > 0)
            for (int c = 0; c < 3; ++c) normals[3 * v + c] = float(sum[3 * v + c] / len);
    }
    return normals;
}

uint8_t color_byte(float c) {
    return uint8_t(std::lround(std::fmin(std::fmax(c, 0.0f), 1.0f) * 255));
}

}  // namespace

void write_blender_ply(const std::string& path, const kb::Mesh& mesh) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    Buffer b;
    b.text(
        "ply\nformat binary_little_endian 1.0\n"
        "comment Created by keybake-make-sample (Blender-style layout)\n");
    b.text("element vertex " + std::to_string(mesh.vertex_count()) + "\n");
    b.text("property float x\nproperty float y\nproperty float z\n");
    b.text("property float nx\nproperty float ny\nproperty float nz\n");
    if (mesh.has_colors())
        b.text(
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property uchar alpha\n");
    b.text("element face " + std::to_string(mesh.face_count()) + "\n");
    b.text("property list uchar uint vertex_indices\nend_header\n");

    const std::vector<float> normals = vertex_normals(mesh);
    constexpr size_t kChunk = 1 << 20;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (int c = 0; c < 3; ++c) b.f32(mesh.positions[3 * v + c]);
        for (int c = 0; c < 3; ++c) b.f32(normals[3 * v + c]);
        if (mesh.has_colors())
            for (int c = 0; c < 4; ++c) b.u8(color_byte(mesh.colors[4 * v + c]));
        if (b.size() > kChunk) b.flush_to(out);
    }
    for (size_t f = 0; f < mesh.face_count(); ++f) {
        uint32_t begin = mesh.face_offsets[f], end = mesh.face_offsets[f + 1];
        if (end - begin > 255)
            throw std::runtime_error(path + ": face " + std::to_string(f) + " has " +
                                     std::to_string(end - begin) + " vertices, over 255");
        b.u8(uint8_t(end - begin));
        for (uint32_t i = begin; i < end; ++i) b.u32(mesh.face_indices[i]);
        if (b.size() > kChunk) b.flush_to(out);
    }
    b.flush_to(out);
    out.close();
    if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace kb

// keybake-make-sample: writes the shipped sample (samples/wave) from the procedural figure,
// one binary little-endian PLY per keyframe in the layout of Blender 3.x's PLY exporter.
#include <algorithm>
#include <bit>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "tests/support/figure.h"

namespace {

struct Options {
    std::string out_dir;
    kb::test::FigureOptions figure;
};

const char* kUsage =
    "Usage: keybake-make-sample OUTDIR [options]\n"
    "Writes OUTDIR/<motion>_01.ply ... one binary PLY per keyframe (Blender 3.x layout).\n"
    "\n"
    "  --vertices N     approximate vertex count (default 1500)\n"
    "  --keyframes K    number of poses (default 11)\n"
    "  --motion M       wave or walk (default wave)\n"
    "  --z-up           Blender axes: Z up, facing -Y (default Y up, facing +Z)\n"
    "  --no-colors      leave out the vertex colours (default with colours)\n";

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

long parse_number(const std::string& flag, const char* value, long min) {
    char* end = nullptr;
    long n = value ? std::strtol(value, &end, 10) : 0;
    if (!value || *end != '\0' || n < min)
        throw std::invalid_argument(flag + " expects a whole number >= " + std::to_string(min) +
                                    ", got '" + (value ? value : "") + "'");
    return n;
}

Options parse_options(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
        if (a == "--vertices") {
            o.figure.target_vertices = size_t(parse_number(a, next, 1)), ++i;
        } else if (a == "--keyframes") {
            o.figure.keyframes = int(parse_number(a, next, 1)), ++i;
        } else if (a == "--motion") {
            std::string m = next ? next : "";
            if (m != "wave" && m != "walk")
                throw std::invalid_argument("--motion expects wave or walk, got '" + m + "'");
            o.figure.motion = m == "wave" ? kb::test::FigureOptions::Motion::wave
                                          : kb::test::FigureOptions::Motion::walk;
            ++i;
        } else if (a == "--z-up") {
            o.figure.z_up = true;
        } else if (a == "--no-colors") {
            o.figure.colors = false;
        } else if (!a.empty() && a[0] == '-') {
            throw std::invalid_argument("unknown option " + a);
        } else if (o.out_dir.empty()) {
            o.out_dir = a;
        } else {
            throw std::invalid_argument("more than one OUTDIR: " + o.out_dir + ", " + a);
        }
    }
    if (o.out_dir.empty()) throw std::invalid_argument("missing OUTDIR");
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    setlocale(LC_ALL, "C");
    if (argc < 2) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    if (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
    }
    Options o;
    try {
        o = parse_options(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "Error: %s\n%s", e.what(), kUsage);
        return 2;
    }
    try {
        std::filesystem::create_directories(o.out_dir);
        const std::vector<kb::Mesh> poses = kb::test::make_figure_poses(o.figure);
        const char* motion =
            o.figure.motion == kb::test::FigureOptions::Motion::wave ? "wave" : "walk";
        // Zero-padded to at least two digits so that plain and natural sort agree.
        const int digits = std::max(2, int(std::to_string(poses.size()).size()));
        for (size_t k = 0; k < poses.size(); ++k) {
            std::string number = std::to_string(k + 1);
            std::string name = std::string(motion) + "_" +
                               std::string(size_t(digits) - number.size(), '0') + number + ".ply";
            write_blender_ply((std::filesystem::path(o.out_dir) / name).string(), poses[k]);
        }
        std::printf("%zu poses, %zu vertices, %zu faces -> %s\n", poses.size(),
                    poses[0].vertex_count(), poses[0].face_count(), o.out_dir.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "Error: %s\n", e.what());
        return 1;
    }
    return 0;
}

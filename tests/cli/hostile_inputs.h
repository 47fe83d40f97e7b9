#pragma once
// Shared by the hostile-input CLI tests (tests/cli/hostile_*_test.cpp): file builders that
// do not use io/'s writers, the bounded run, and the RefusedInput test, whose cases each
// file instantiates.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "tests/support/fixtures.h"

namespace kb::hostile {

namespace fs = std::filesystem;

// A correct reader of these tiny files needs a few MiB; keybake's threads and malloc arenas
// reserve about 200 MiB of address space with --threads 2.
inline constexpr size_t kAddressSpace = size_t(512) << 20;
inline constexpr long kMaxRssKib = 200 * 1024;
// `render` maps the renderer's libraries first (about 1 GiB of address space with llvmpipe);
// a reader that tried to allocate for a count of 2^31 or 10^9 would still exceed this.
inline constexpr size_t kRenderAddressSpace = size_t(2) << 30;

inline test::RunResult run_bounded(const std::vector<std::string>& args) {
    test::RunOptions o;
    o.address_space_bytes = kAddressSpace;
    return test::run_keybake(args, o);
}

// ---- File builders (independent of io/'s writers).

inline const float kTetra[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
inline const char* const kTetraVertexLines = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
inline const char* const kTetraFaceLines = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// An ascii PLY: 9 header lines, so vertex i is on line 10 + i and face j on 10 + #V + j.
inline std::string ascii_ply(const std::string& vertex_lines, const std::string& face_lines,
                             const std::string& vcount = "4", const std::string& fcount = "4",
                             const std::string& list = "uchar int") {
    return "ply\nformat ascii 1.0\nelement vertex " + vcount +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " + fcount +
           "\nproperty list " + list + " vertex_indices\nend_header\n" + vertex_lines + face_lines;
}

// Blanks at the end of every line: legal, and they make a short or truncated body long
// enough to pass the readers' first check (the counts against the file size), so that
// the record-by-record checks are reached.
inline std::string padded(const std::string& lines) {
    std::string s;
    for (char c : lines) s += c == '\n' ? std::string(40, ' ') + "\n" : std::string(1, c);
    return s;
}

template <typename T>
inline void put_le(std::string& s, T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // x86 and ARM Linux: little-endian already
    s.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// A binary little-endian PLY of the tetrahedron with `list` as the face list types;
// `coord` float or double. Vertex data starts at header().size().
struct BinaryPly {
    std::string coord = "float", count_type = "uchar", index_type = "int";
    std::vector<std::vector<double>> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    std::vector<std::vector<int64_t>> faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

    std::string header() const {
        return "ply\nformat binary_little_endian 1.0\nelement vertex " +
               std::to_string(positions.size()) + "\nproperty " + coord + " x\nproperty " + coord +
               " y\nproperty " + coord + " z\nelement face " + std::to_string(faces.size()) +
               "\nproperty list " + count_type + " " + index_type + " vertex_indices\nend_header\n";
    }
    static size_t size_of(const std::string& t) {
        if (t == "uchar" || t == "uint8" || t == "char" || t == "int8") return 1;
        if (t == "ushort" || t == "uint16" || t == "short" || t == "int16") return 2;
        if (t == "double" || t == "float64") return 8;
        return 4;
    }
    static void put(std::string& s, const std::string& type, double v) {
        if (type == "float" || type == "float32") return put_le(s, float(v));
        if (type == "double" || type == "float64") return put_le(s, v);
        uint64_t u = uint64_t(int64_t(v));  // two's complement, little-endian
        for (size_t i = 0; i < size_of(type); ++i) s.push_back(char(u >> (8 * i)));
    }
    std::string bytes() const {
        std::string s = header();
        for (const auto& p : positions)
            for (double c : p) put(s, coord, c);
        for (const auto& f : faces) {
            put(s, count_type, double(f.size()));
            for (int64_t i : f) put(s, index_type, double(i));
        }
        return s;
    }
    // Byte offset of face j's list count.
    size_t face_offset(size_t j) const {
        size_t at = header().size() + positions.size() * 3 * size_of(coord);
        for (size_t k = 0; k < j; ++k)
            at += size_of(count_type) + faces[k].size() * size_of(index_type);
        return at;
    }
};

// An ascii OFF: vertex i is on line 3 + i and face j on 3 + #V + j.
inline std::string ascii_off(const std::string& vertex_lines, const std::string& face_lines,
                             const std::string& counts = "4 4 0") {
    return "OFF\n" + counts + "\n" + vertex_lines + face_lines;
}

// OFF BINARY as OpenMesh writes it (little-endian, no face colour counts): the counts at
// byte 11, the vertices at byte 23.
inline constexpr int64_t kActual = INT64_MIN;  // binary_off: write the real count
inline std::string binary_off(const std::vector<float>& coords,
                              const std::vector<std::vector<int>>& faces, int64_t vcount = kActual,
                              int64_t fcount = kActual) {
    std::string s = "OFF BINARY\n";
    put_le(s, uint32_t(vcount != kActual ? vcount : int64_t(coords.size() / 3)));
    put_le(s, uint32_t(fcount != kActual ? fcount : int64_t(faces.size())));
    put_le(s, int32_t(0));
    for (float c : coords) put_le(s, c);
    for (const auto& f : faces) {
        put_le(s, int32_t(f.size()));
        for (int i : f) put_le(s, int32_t(i));
    }
    return s;
}
inline const std::vector<float> kTetraCoords = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
inline const std::vector<std::vector<int>> kTetraFaces = {
    {0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

inline Mesh tetra_mesh(float scale = 1) {
    Mesh m;
    for (const auto& p : kTetra)
        for (float c : p) m.positions.push_back(c * scale);
    m.face_offsets = {0, 3, 6, 9, 12};
    m.face_indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    return m;
}

// Everything a refused run may have left under `dir`: nothing is allowed.
inline std::vector<std::string> files_under(const std::string& dir) {
    std::vector<std::string> found;
    std::error_code ec;
    if (!fs::exists(dir, ec)) return found;
    for (const auto& e : fs::recursive_directory_iterator(dir, ec))
        found.push_back(e.path().string());
    return found;
}

// ---- One refused input.

struct Refused {
    std::string name;   // test name
    std::string file;   // the hostile file's name in the test's directory ("" = none)
    std::string bytes;  // its contents
    // What the message must hold after "Error: ": `starts` (default: the file's path and
    // ": "), then each of `contains` (the place, the problem).
    std::string starts;
    std::vector<std::string> contains;
    std::vector<std::string> args;  // more bake options
    bool info = true;               // `keybake info FILE` must refuse it as well

    Refused(std::string name_, std::string file_, std::string bytes_, std::string starts_,
            std::vector<std::string> contains_, std::vector<std::string> args_ = {},
            bool info_ = true)
        : name(std::move(name_)),
          file(std::move(file_)),
          bytes(std::move(bytes_)),
          starts(std::move(starts_)),
          contains(std::move(contains_)),
          args(std::move(args_)),
          info(info_) {}
};

inline void PrintTo(const Refused& r, std::ostream* os) {
    *os << r.name;
}

class RefusedInput : public ::testing::TestWithParam<Refused> {};

inline void expect_refused(const test::RunResult& r, const std::string& starts,
                           const std::vector<std::string>& contains, const std::string& what) {
    EXPECT_EQ(r.code, 2) << what << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("Error: " + starts, 0), 0u) << what << "\nstderr: " << r.err;
    for (const std::string& c : contains)
        EXPECT_NE(r.err.find(c), std::string::npos)
            << what << ": the message lacks \"" << c << "\"\nstderr: " << r.err;
    // One message: no second error line, no stack of warnings.
    EXPECT_EQ(r.err.find("Error: ", 1), std::string::npos) << r.err;
    EXPECT_LT(r.max_rss_kib, kMaxRssKib) << what << ": peak resident memory";
}

inline std::string param_name(const ::testing::TestParamInfo<Refused>& info) {
    return info.param.name;
}

}  // namespace kb::hostile

// keybake's own OFF reader: [ST][C][N]OFF in ascii and Geomview's OFF BINARY, every count
// checked against the file size before anything is allocated.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "io/mesh_reader.h"
#include "io/text_scan.h"

namespace kb {
namespace {

std::string str(uint64_t v) {
    return std::to_string(v);
}

// What the keyword says each vertex carries, in Geomview's order: x y z [nx ny nz]
// [r g b [a]] [s t].
struct Layout {
    bool normals = false;
    bool colors = false;
    bool texcoords = false;
};

// Colours are read raw; whether they are 0..255 integers or 0..1 floats is decided once
// for the whole file (integers when any value is above 1), then they are scaled, clamped
// and missing alphas set to 1.
void finish_colors(Mesh& m, float max_value) {
    const float scale = max_value > 1.0f ? 1.0f / 255.0f : 1.0f;
    for (size_t i = 0; i < m.colors.size(); ++i) {
        float& c = m.colors[i];
        if (std::isnan(c)) {
            c = 1.0f;  // no alpha given
            continue;
        }
        c = std::clamp(c * scale, 0.0f, 1.0f);
    }
}

struct AsciiOff {
    scan::Cursor c;
    const std::string& name;

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(name + ": line " + str(c.line) + ": " + what);
    }
    [[noreturn]] void fail(const char* what, uint64_t i, const std::string& more) const {
        fail(std::string(what) + " " + str(i) + ": " + more);
    }

    uint64_t read_count(const char* what) {
        c.skip_space();
        if (c.at_end()) fail(std::string("the file ends before the ") + what);
        std::string_view tok = c.peek_token();
        int64_t v;
        if (!c.take_int(v)) fail(std::string("expected the ") + what + ", found " + quoted(tok));
        if (v < 0 || v > int64_t(UINT32_MAX))
            fail(std::string("the ") + what + " " + std::string(tok) + " is out of range");
        return uint64_t(v);
    }

    Mesh parse(const Layout& lay) {
        const uint64_t vcount = read_count("vertex count");
        const uint64_t fcount = read_count("face count");
        c.skip_blanks();
        if (!c.at_line_end()) {
            std::string_view tok = c.peek_token();
            int64_t edges;
            if (!c.take_int(edges) || edges < 0)
                fail("expected the edge count, found " + quoted(tok));
            c.skip_blanks();
            if (!c.at_line_end())
                fail("unexpected " + quoted(c.peek_token()) + " after the counts");
        }

        // At least 2 bytes (a digit and a separator) per value, the last one excepted.
        const unsigned vmin =
            2 * (3 + (lay.normals ? 3 : 0) + (lay.colors ? 3 : 0) + (lay.texcoords ? 2 : 0));
        const uint64_t room = uint64_t(c.end - c.p) + 1;
        if (vcount > room / vmin || fcount > (room - vcount * vmin) / 8)
            fail("the header declares " + str(vcount) + " vertices and " + str(fcount) +
                 " faces, more than the rest of the file (" + str(uint64_t(c.end - c.p)) +
                 " bytes) can hold");

        Mesh m;
        m.positions.resize(size_t(3 * vcount));
        if (lay.colors) m.colors.resize(size_t(4 * vcount));
        if (lay.texcoords) m.uvs.resize(size_t(2 * vcount));
        float color_max = 0.0f;
        const unsigned base = 3 + (lay.normals ? 3 : 0);
        const unsigned extra = lay.texcoords ? 2 : 0;
        for (uint64_t i = 0; i < vcount; ++i) {
            c.skip_space();
            if (c.at_end())
                fail("vertex", i,
                     "truncated: the file ends, the header declares " + str(vcount) + " vertices");
            double vals[16];
            unsigned n = 0;
            for (;;) {
                c.skip_blanks();
                if (c.at_line_end()) break;
                const char* at = c.p;
                if (n == 16) fail("vertex", i, "too many values on the line");
                if (!c.take_double(vals[n], n < 3))
                    fail("vertex", i,
                         "expected a " + std::string(n < 3 ? "finite " : "") + "number, found " +
                             quoted(c.token_at(at)));
                ++n;
            }
            bool ok =
                lay.colors ? (n == base + 3 + extra || n == base + 4 + extra) : n == base + extra;
            if (!ok)
                fail("vertex", i,
                     "expected " + std::to_string(base + extra + (lay.colors ? 3 : 0)) +
                         (lay.colors ? " or " + std::to_string(base + extra + 4) : "") +
                         " values, found " + std::to_string(n));
            for (int k = 0; k < 3; ++k) {
                if (std::fabs(vals[k]) > FLT_MAX)
                    fail("vertex", i,
                         "coordinate " + std::to_string(vals[k]) + " does not fit float");
                m.positions[3 * i + k] = float(vals[k]);
            }
            if (lay.colors) {
                unsigned nc = n - base - extra;
                float* col = m.colors.data() + 4 * i;
                for (unsigned k = 0; k < nc; ++k) {
                    double v = vals[base + k];
                    if (!std::isfinite(v)) fail("vertex", i, "colour is not a finite number");
                    col[k] = float(std::clamp(v, -1.0, 256.0));
                    color_max = std::max(color_max, col[k]);
                }
                if (nc == 3) col[3] = NAN;
            }
            for (unsigned k = 0; k < extra; ++k) {  // s t, the last two values (STOFF)
                double v = vals[n - extra + k];
                if (!std::isfinite(v) || std::fabs(v) > FLT_MAX)
                    fail("vertex", i,
                         "texture coordinate " + std::to_string(v) + " is not a finite float");
                m.uvs[2 * i + k] = float(v);
            }
        }
        if (lay.colors) finish_colors(m, color_max);

        if (fcount > 0) {
            m.face_offsets.reserve(size_t(fcount + 1));
            m.face_offsets.push_back(0);
        }
        for (uint64_t f = 0; f < fcount; ++f) {
            c.skip_space();
            if (c.at_end())
                fail("face", f,
                     "truncated: the file ends, the header declares " + str(fcount) + " faces");
            int64_t n;
            if (!c.take_int(n))
                fail("face", f, "expected a vertex count, found " + quoted(c.peek_token()));
            if (n < 3)
                fail("face", f, "has " + std::to_string(n) + " vertices, a face needs at least 3");
            if (uint64_t(n) > vcount)
                fail("face", f,
                     "has " + str(uint64_t(n)) + " vertices, more than the " + str(vcount) +
                         " in the file");
            if (m.face_indices.size() + uint64_t(n) > UINT32_MAX)
                fail("face", f, "too many face indices in total");
            if (f == 0)
                m.face_indices.reserve(size_t(
                    std::min(fcount * uint64_t(n), uint64_t(c.end - c.p) / 2 + uint64_t(n))));
            for (int64_t k = 0; k < n; ++k) {
                c.skip_blanks();
                if (c.at_line_end())
                    fail("face", f,
                         "the line ends after " + std::to_string(k) + " of " + std::to_string(n) +
                             " vertex indices");
                const char* at = c.p;
                int64_t v;
                if (!c.take_int(v))
                    fail("face", f, "expected a vertex index, found " + quoted(c.token_at(at)));
                if (v < 0 || uint64_t(v) >= vcount)
                    fail("face", f,
                         "vertex index " + std::string(c.token_at(at)) + " out of range (" +
                             str(vcount) + " vertices)");
                m.face_indices.push_back(uint32_t(v));
            }
            m.face_offsets.push_back(uint32_t(m.face_indices.size()));
            // A face colour may follow (a colormap index, RGB or RGBA): checked, ignored.
            for (int k = 0;; ++k) {
                c.skip_blanks();
                if (c.at_line_end()) break;
                const char* at = c.p;
                double v;
                if (k == 4 || !c.take_double(v, false))
                    fail("face", f,
                         "unexpected " + quoted(c.token_at(at)) + " after the vertex indices");
            }
        }
        c.skip_space();
        if (!c.at_end()) fail("unexpected " + quoted(c.peek_token()) + " after the last face");
        return m;
    }
};

// Geomview's OFF BINARY: int32 counts, float32 vertex data, each face as int32 n, n int32
// indices, int32 colour count and that many float32. OpenMesh writes it little-endian and
// without the colour count: the reader tries each reading and keeps the one that fits.
struct BinaryOff {
    const char* data;
    size_t size;
    size_t pos;
    bool big_endian;
    bool color_count;
    const std::string& name;
    size_t mark = 0;

    std::string reading() const {
        return std::string(" (read as ") + (big_endian ? "big" : "little") + "-endian" +
               (color_count ? "" : ", no face colour counts") + ")";
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(name + ": byte " + str(mark) + ": " + what + reading());
    }
    void need(const char* what, uint64_t i, size_t n) {
        mark = pos;
        if (size - pos < n) fail(std::string(what) + " " + str(i) + ": truncated (file ends)");
    }
    int32_t int_at(size_t p) const { return scan::load<int32_t>(data + p, big_endian); }
    float float_at(size_t p) const { return scan::load<float>(data + p, big_endian); }

    // Whether the counts can fit the file at all under this reading.
    bool plausible(unsigned vfloats) const {
        if (size - pos < 12) return false;
        int64_t v = int_at(pos), f = int_at(pos + 4);
        uint64_t room = size - pos - 12;
        uint64_t fmin = color_count ? 20 : 16;
        return v >= 0 && f >= 0 && uint64_t(v) <= room / (4 * vfloats) &&
               uint64_t(f) <= (room - uint64_t(v) * 4 * vfloats) / fmin;
    }

    Mesh parse(const Layout& lay) {
        const unsigned vfloats =
            3 + (lay.normals ? 3 : 0) + (lay.colors ? 4 : 0) + (lay.texcoords ? 2 : 0);
        const uint64_t vcount = uint32_t(int_at(pos)), fcount = uint32_t(int_at(pos + 4));
        pos += 12;
        Mesh m;
        m.positions.resize(size_t(3 * vcount));
        if (lay.colors) m.colors.resize(size_t(4 * vcount));
        if (lay.texcoords) m.uvs.resize(size_t(2 * vcount));
        for (uint64_t i = 0; i < vcount; ++i) {
            need("vertex", i, 4 * vfloats);
            for (unsigned k = 0; k < vfloats; ++k) {
                float v = float_at(pos + 4 * k);
                bool uv = lay.texcoords && k >= vfloats - 2;  // s t come last
                bool used =
                    k < 3 || uv ||
                    (lay.colors && k >= (lay.normals ? 6u : 3u) && k < (lay.normals ? 10u : 7u));
                if (used && !std::isfinite(v)) {
                    mark = pos + 4 * k;
                    fail("vertex " + str(i) + ": value " + std::to_string(k) +
                         " is not a finite number");
                }
                if (k < 3) m.positions[3 * i + k] = v;
                if (uv) m.uvs[2 * i + (k - (vfloats - 2))] = v;
            }
            if (lay.colors) {
                size_t c0 = pos + 4 * (lay.normals ? 6 : 3);
                for (int k = 0; k < 4; ++k)
                    m.colors[4 * i + k] = std::clamp(float_at(c0 + 4 * k), 0.0f, 1.0f);
            }
            pos += 4 * vfloats;
        }
        if (fcount > 0) {
            m.face_offsets.reserve(size_t(fcount + 1));
            m.face_offsets.push_back(0);
        }
        for (uint64_t f = 0; f < fcount; ++f) {
            need("face", f, 4);
            int64_t n = int_at(pos);
            pos += 4;
            if (n < 3)
                fail("face " + str(f) + ": has " + std::to_string(n) +
                     " vertices, a face needs at least 3");
            if (uint64_t(n) > vcount)
                fail("face " + str(f) + ": has " + str(uint64_t(n)) + " vertices, more than the " +
                     str(vcount) + " in the file");
            if (m.face_indices.size() + uint64_t(n) > UINT32_MAX)
                fail("face " + str(f) + ": too many face indices in total");
            if (f == 0)
                m.face_indices.reserve(
                    size_t(std::min(fcount * uint64_t(n), (size - pos) / 4 + uint64_t(n))));
            need("face", f, 4 * size_t(n));
            for (int64_t k = 0; k < n; ++k) {
                int64_t v = int_at(pos);
                if (v < 0 || uint64_t(v) >= vcount) {
                    mark = pos;
                    fail("face " + str(f) + ": vertex index " + std::to_string(v) +
                         " out of range (" + str(vcount) + " vertices)");
                }
                m.face_indices.push_back(uint32_t(v));
                pos += 4;
            }
            m.face_offsets.push_back(uint32_t(m.face_indices.size()));
            if (color_count) {
                need("face", f, 4);
                int64_t k = int_at(pos);
                if (k < 0 || k > 4)
                    fail("face " + str(f) + ": colour count " + std::to_string(k) +
                         " (0 to 4 expected)");
                pos += 4;
                need("face", f, 4 * size_t(k));
                pos += 4 * size_t(k);
            }
        }
        return m;
    }
};

Mesh parse_binary(const char* data, size_t size, size_t start, const Layout& lay,
                  const std::string& name) {
    const unsigned vfloats =
        3 + (lay.normals ? 3 : 0) + (lay.colors ? 4 : 0) + (lay.texcoords ? 2 : 0);
    if (size - start < 12)
        throw InputError(name + ": byte " + str(start) +
                         ": OFF BINARY: truncated before the counts (file ends)");
    // Geomview's big-endian form first, then OpenMesh's little-endian one, then Geomview's
    // layout in little-endian. (Big-endian without colour counts is written by nobody, and
    // would read a single-face Geomview file that lost its last 4 bytes as valid.)
    const bool readings[3][2] = {{true, true}, {false, false}, {false, true}};
    std::string first_error;
    for (const auto& r : readings) {
        BinaryOff b{data, size, start, r[0], r[1], name};
        if (!b.plausible(vfloats)) continue;
        try {
            Mesh m = b.parse(lay);
            if (b.pos == size) return m;
            if (first_error.empty())
                first_error = name + ": byte " + str(b.pos) + ": " + str(size - b.pos) +
                              " bytes after the last face" + b.reading();
        } catch (const InputError& e) {
            if (first_error.empty()) first_error = e.what();
        }
    }
    if (first_error.empty()) {
        BinaryOff b{data, size, start, true, true, name};
        first_error = name + ": byte " + str(start) + ": OFF BINARY counts (" +
                      std::to_string(b.int_at(start)) + " vertices, " +
                      std::to_string(b.int_at(start + 4)) +
                      " faces read big-endian) do not fit the file size in either byte order";
    }
    throw InputError(first_error);
}

}  // namespace

Mesh parse_off(const char* data, size_t size, const std::string& name) {
    if (size == 0) throw InputError(name + ": empty file (not an OFF file)");
    scan::Cursor c{data, data + size, 1, true};
    c.skip_space();
    if (c.at_end()) throw InputError(name + ": no OFF keyword (the file has only comments)");
    const std::string_view tok = c.peek_token();
    Layout lay;
    bool four = false, ndim = false;
    size_t i = 0;
    for (;;) {
        std::string_view rest = tok.substr(i);
        if (rest.starts_with("OFF")) break;
        if (rest.starts_with("ST") && !lay.texcoords) {
            lay.texcoords = true;
            i += 2;
        } else if (rest.starts_with("C") && !lay.colors) {
            lay.colors = true;
            ++i;
        } else if (rest.starts_with("N") && !lay.normals) {
            lay.normals = true;
            ++i;
        } else if (rest.starts_with("4") && !four) {
            four = true;
            ++i;
        } else if (rest.starts_with("n") && !ndim) {
            ndim = true;
            ++i;
        } else {
            throw InputError(name + ": line " + str(c.line) +
                             ": not an OFF file (expected a [ST][C][N]OFF keyword, found " +
                             quoted(tok) + ")");
        }
    }
    if (four)
        throw InputError(name + ": line " + str(c.line) + ": " + quoted(tok.substr(0, i + 3)) +
                         ": 4-dimensional (4OFF) vertices are not supported");
    if (ndim)
        throw InputError(name + ": line " + str(c.line) + ": " + quoted(tok.substr(0, i + 3)) +
                         ": n-dimensional (nOFF) vertices are not supported");
    c.p += i + 3;  // counts may be glued to the keyword: "OFF8 6 12"
    c.skip_blanks();
    if (c.peek_token() == "BINARY") {
        c.take_token();
        c.skip_blanks();
        if (!c.at_line_end())
            throw InputError(name + ": line " + str(c.line) + ": unexpected " +
                             quoted(c.peek_token()) + " after OFF BINARY");
        c.skip_line();  // the payload starts right after this line's '\n'
        return parse_binary(data, size, size_t(c.p - data), lay, name);
    }
    AsciiOff a{c, name};
    return a.parse(lay);
}

}  // namespace kb

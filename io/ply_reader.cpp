// keybake's own PLY reader: strict header, ascii and binary bodies, every count checked
// against the file size before anything is allocated.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "io/mesh_reader.h"
#include "io/ply_types.h"
#include "io/text_scan.h"

namespace kb {
namespace {

using ply::is_integer;
using ply::parse_type;
using ply::Type;
using ply::type_max;
using ply::type_min;
using ply::type_name;
using ply::type_size;

// What a property means to keybake; everything else is read and dropped.
enum class Role : uint8_t {
    skip,
    x,
    y,
    z,
    red,
    green,
    blue,
    alpha,
    u,
    v,
    indices,
    corner_uv,
    texnumber
};

struct Property {
    std::string name;
    bool list = false;
    Type count_type = Type::u8;  // lists only
    Type type = Type::f32;       // the scalar's type, or the list items' type
    Role role = Role::skip;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
    size_t line = 0;  // header line of its `element` line
};

enum class Format { ascii, binary_le, binary_be };

struct Header {
    Format format = Format::ascii;
    std::vector<Element> elements;
    int vertex = -1;  // index into elements, or -1
    int face = -1;
    bool colors = false;
    bool uvs = false;
    std::vector<std::string> textures;  // comment TextureFile NAME, in order (texnumber)
    std::vector<std::string> warnings;  // for Mesh::warnings, once the header is known good
    bool corner_uvs = false;            // a face texcoord list (MeshLab)
    size_t body = 0;                    // byte offset of the first body byte
    size_t body_line = 1;               // line number of that byte (ascii)
};

std::string str(uint64_t v) {
    return std::to_string(v);
}

// Splits a header line into blank-separated tokens.
std::vector<std::string_view> split(std::string_view text) {
    std::vector<std::string_view> tokens;
    size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && scan::is_blank(text[i])) ++i;
        size_t b = i;
        while (i < text.size() && !scan::is_blank(text[i])) ++i;
        if (i > b) tokens.push_back(text.substr(b, i - b));
    }
    return tokens;
}

bool parse_count(std::string_view s, uint64_t& v) {
    if (s.empty() || s.size() > 19) return false;
    v = 0;
    for (char c : s) {
        if (c < '0' || c > '9') return false;
        v = v * 10 + uint64_t(c - '0');
    }
    return true;
}

Role vertex_role(std::string_view n) {
    if (n == "x") return Role::x;
    if (n == "y") return Role::y;
    if (n == "z") return Role::z;
    if (n == "red" || n == "diffuse_red") return Role::red;
    if (n == "green" || n == "diffuse_green") return Role::green;
    if (n == "blue" || n == "diffuse_blue") return Role::blue;
    if (n == "alpha" || n == "diffuse_alpha") return Role::alpha;
    // Texture coordinates in every spelling exporters write: Blender "s t", MeshLab and
    // others "u v", "texture_u texture_v", "texture_s texture_t".
    if (n == "s" || n == "u" || n == "texture_u" || n == "texture_s") return Role::u;
    if (n == "t" || n == "v" || n == "texture_v" || n == "texture_t") return Role::v;
    return Role::skip;
}

// Sets the roles of the vertex and face properties and checks that what keybake needs is
// there. `fail` throws with a header line.
template <typename Fail>
void assign_roles(Header& h, Fail fail) {
    if (h.vertex >= 0) {
        Element& e = h.elements[size_t(h.vertex)];
        bool seen[size_t(Role::indices)] = {};
        for (Property& p : e.props) {
            Role r = vertex_role(p.name);
            if (r == Role::skip) continue;
            if (p.list) {
                if (r == Role::x || r == Role::y || r == Role::z)
                    fail(e.line, "vertex property " + quoted(p.name) +
                                     " is a list, keybake needs a scalar");
                continue;  // a colour list is nothing we know: skip it
            }
            if (seen[size_t(r)]) continue;  // "red" and "diffuse_red", "s" and "u": the first wins
            seen[size_t(r)] = true;
            p.role = r;
        }
        for (Role r : {Role::x, Role::y, Role::z})
            if (!seen[size_t(r)] && e.count > 0)
                fail(e.line, std::string("the vertex element has no \"") + "xyz"[int(r) - 1] +
                                 "\" property");
        h.colors = seen[size_t(Role::red)] && seen[size_t(Role::green)] && seen[size_t(Role::blue)];
        if (!h.colors)
            for (Property& p : e.props)
                if (p.role >= Role::red && p.role <= Role::alpha) p.role = Role::skip;
        h.uvs = seen[size_t(Role::u)] && seen[size_t(Role::v)];
        if (!h.uvs)
            for (Property& p : e.props)
                if (p.role == Role::u || p.role == Role::v) p.role = Role::skip;
    }
    if (h.face >= 0) {
        Element& e = h.elements[size_t(h.face)];
        bool found = false;
        for (Property& p : e.props) {
            if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
            if (!p.list) fail(e.line, "face property " + quoted(p.name) + " must be a list");
            if (!is_integer(p.type))
                fail(e.line, "face property " + quoted(p.name) + " has index type " +
                                 type_name(p.type) + ", an integer type is needed");
            if (found) fail(e.line, "the face element has two vertex index lists");
            found = true;
            p.role = Role::indices;
        }
        // MeshLab's per-corner texture coordinates (2 per corner) and the TextureFile each
        // face uses.
        for (Property& p : e.props) {
            if (p.name == "texcoord" && p.list && !h.corner_uvs) {
                p.role = Role::corner_uv;
                h.corner_uvs = true;
            } else if (p.name == "texnumber" && !p.list && is_integer(p.type)) {
                p.role = Role::texnumber;
            }
        }
        if (!found && e.count > 0) fail(e.line, "the face element has no vertex_indices list");
    }
}

// The fewest body bytes one record of `e` can take: binary, exactly the scalars, the list
// counts and 3 indices per face; ascii, 2 bytes (a digit and a separator) per value.
uint64_t min_record_bytes(const Element& e, Format f) {
    uint64_t bytes = 0;
    for (const Property& p : e.props) {
        uint64_t items = p.role == Role::indices ? 3 : 0;
        if (f == Format::ascii)
            bytes += 2 * (1 + items);
        else
            bytes +=
                p.list ? type_size(p.count_type) + items * type_size(p.type) : type_size(p.type);
    }
    return bytes;
}

Header parse_header(const char* data, size_t size, const std::string& name) {
    auto fail = [&](size_t line, const std::string& what) {
        throw InputError(name + ": header line " + str(line) + ": " + what);
    };
    if (size == 0) throw InputError(name + ": empty file (not a PLY file)");
    Header h;
    bool have_format = false, ended = false;
    size_t pos = 0, line = 0;
    while (pos < size && !ended) {
        ++line;
        const char* b = data + pos;
        const void* nl = std::memchr(b, '\n', size - pos);
        const char* e = nl ? static_cast<const char*>(nl) : data + size;
        pos = size_t(e - data) + (nl ? 1 : 0);
        std::string_view text(b, size_t(e - b));
        while (!text.empty() && scan::is_blank(text.back())) text.remove_suffix(1);
        if (line == 1) {
            if (text != "ply")
                throw InputError(name + ": not a PLY file (the first line is " + quoted(text) +
                                 ", expected \"ply\")");
            continue;
        }
        std::vector<std::string_view> t = split(text);
        std::string_view kw = t.empty() ? std::string_view() : t[0];
        if (kw == "comment" && t.size() > 2 && t[1] == "TextureFile") {
            // The rest of the line, spaces included (MeshLab, Blender: a file name).
            size_t at = text.find("TextureFile") + std::string_view("TextureFile").size();
            std::string_view rest = text.substr(at);
            while (!rest.empty() && scan::is_blank(rest.front())) rest.remove_prefix(1);
            h.textures.emplace_back(rest);
            continue;
        }
        if (kw == "comment" || kw == "obj_info") continue;
        if (kw == "format") {
            if (have_format) fail(line, "a second format line");
            if (t.size() != 3)
                fail(line, "expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
            if (t[1] == "ascii")
                h.format = Format::ascii;
            else if (t[1] == "binary_little_endian")
                h.format = Format::binary_le;
            else if (t[1] == "binary_big_endian")
                h.format = Format::binary_be;
            else
                fail(line, "unknown format " + quoted(t[1]));
            if (t[2] != "1.0") fail(line, "unsupported PLY version " + quoted(t[2]));
            have_format = true;
        } else if (kw == "element") {
            if (!have_format) fail(line, "element before the format line");
            if (t.size() != 3) fail(line, "expected \"element NAME COUNT\"");
            Element el;
            el.name = std::string(t[1]);
            el.line = line;
            if (!parse_count(t[2], el.count))
                fail(line, "element count " + quoted(t[2]) + " is not a whole number");
            if (el.count > UINT32_MAX)
                fail(line, "element " + quoted(t[1]) + " count " + str(el.count) + " is too large");
            int index = int(h.elements.size());
            if (el.name == "vertex" || el.name == "face") {
                int& slot = el.name == "vertex" ? h.vertex : h.face;
                if (slot >= 0) fail(line, "a second " + el.name + " element");
                slot = index;
            }
            h.elements.push_back(std::move(el));
        } else if (kw == "property") {
            if (h.elements.empty()) fail(line, "property before any element");
            Property p;
            size_t ti = 1;
            if (t.size() > 1 && t[1] == "list") {
                p.list = true;
                if (t.size() != 5) fail(line, "expected \"property list COUNT_TYPE TYPE NAME\"");
                if (!parse_type(t[2], p.count_type))
                    fail(line, "unknown property type " + quoted(t[2]));
                if (!is_integer(p.count_type))
                    fail(line, "list count type " + quoted(t[2]) + " is not an integer type");
                ti = 3;
            } else if (t.size() != 3) {
                fail(line, "expected \"property TYPE NAME\"");
            }
            if (!parse_type(t[ti], p.type)) fail(line, "unknown property type " + quoted(t[ti]));
            p.name = std::string(t[ti + 1]);
            Element& el = h.elements.back();
            for (const Property& q : el.props)
                if (q.name == p.name)
                    fail(line, "element " + quoted(el.name) + " has two properties named " +
                                   quoted(p.name));
            el.props.push_back(std::move(p));
        } else if (kw == "end_header") {
            if (t.size() != 1) fail(line, "unexpected text after end_header");
            ended = true;
        } else if (h.elements.empty() && line > 2) {
            // Blender 2.4x wrote its "Created by ..." line without the comment keyword.
            h.warnings.push_back(name + ": header line " + str(line) + ": " + quoted(text) +
                                 " is not a PLY keyword, read as a comment");
        } else {
            fail(line, "unknown header line " + quoted(text));
        }
    }
    if (!ended)
        throw InputError(name + ": the header has no end_header line (the file ends at byte " +
                         str(size) + ")");
    if (!have_format) fail(line, "the header has no format line");
    h.body = pos;
    h.body_line = line + 1;
    assign_roles(h, fail);

    // Counts against the file size, before anything is allocated.
    // The last ascii value needs no separator: one byte of slack.
    const uint64_t body_bytes = size - h.body;
    uint64_t room = body_bytes + (h.format == Format::ascii ? 1 : 0);
    for (const Element& el : h.elements) {
        uint64_t rec = min_record_bytes(el, h.format);
        if (rec == 0 || el.count == 0) continue;
        if (el.count > room / rec)
            fail(el.line, "element " + quoted(el.name) + " declares " + str(el.count) +
                              " records of at least " + str(rec) + " bytes each, but the file " +
                              "has only " + str(body_bytes) + " bytes after the header");
        room -= el.count * rec;
    }
    return h;
}

// Reads the ascii body.
struct AsciiSource {
    scan::Cursor c;
    const std::string& name;
    const Element* el = nullptr;
    uint64_t index = 0;

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(name + ": line " + str(c.line) + ": " + el->name + " " + str(index) +
                         ": " + what);
    }
    size_t bytes_left() const { return size_t(c.end - c.p); }
    static constexpr size_t min_index_bytes = 2;

    void begin_record() {
        c.skip_space();
        if (c.at_end())
            fail("truncated: the file ends, the header declares " + str(el->count) + " " +
                 el->name + " records");
    }
    void end_record() {
        c.skip_blanks();
        if (!c.at_line_end())
            fail("unexpected " + quoted(c.peek_token()) + " after the last property (" +
                 str(el->props.size()) + " declared)");
    }
    void value_start(const Property& p) {
        c.skip_blanks();
        if (c.at_line_end()) fail("the line ends before property " + quoted(p.name));
    }
    int64_t read_int(Type t, const Property& p) {
        value_start(p);
        int64_t v;
        const char* at = c.p;
        if (!c.take_int(v))
            fail("property " + quoted(p.name) + ": expected an integer, found " +
                 quoted(c.token_at(at)));
        if (v < type_min(t) || v > type_max(t))
            fail("property " + quoted(p.name) + ": " + std::string(c.token_at(at)) +
                 " does not fit " + type_name(t));
        return v;
    }
    double read_real(Type t, const Property& p) {
        if (is_integer(t)) return double(read_int(t, p));
        value_start(p);
        double v;
        const char* at = c.p;
        if (!c.take_double(v))
            fail("property " + quoted(p.name) + ": expected a finite number, found " +
                 quoted(c.token_at(at)));
        if (t == Type::f32 && std::fabs(v) > FLT_MAX)
            fail("property " + quoted(p.name) + ": " + std::string(c.token_at(at)) +
                 " does not fit float");
        return v;
    }
    void skip_value(Type t, const Property& p) {
        if (is_integer(t)) {
            read_int(t, p);
            return;
        }
        value_start(p);
        double v;
        const char* at = c.p;
        if (!c.take_double(v, false))
            fail("property " + quoted(p.name) + ": expected a number, found " +
                 quoted(c.token_at(at)));
    }
    void skip(const Property& p) {
        if (!p.list) return skip_value(p.type, p);
        int64_t n = read_int(p.count_type, p);
        if (n < 0)
            fail("property " + quoted(p.name) + ": negative list length " + std::to_string(n));
        for (int64_t i = 0; i < n; ++i) skip_value(p.type, p);
    }
    void finish() {
        c.skip_space();
        if (!c.at_end())
            throw InputError(name + ": line " + str(c.line) + ": unexpected " +
                             quoted(c.peek_token()) + " after the last element");
    }
};

// An integer of type t at p in the given byte order (0 for the float types).
[[gnu::always_inline]] inline int64_t load_int(const char* p, Type t, bool big_endian) {
    switch (t) {
        case Type::i8:
            return int8_t(*p);
        case Type::u8:
            return uint8_t(*p);
        case Type::i16:
            return scan::load<int16_t>(p, big_endian);
        case Type::u16:
            return scan::load<uint16_t>(p, big_endian);
        case Type::i32:
            return scan::load<int32_t>(p, big_endian);
        case Type::u32:
            return scan::load<uint32_t>(p, big_endian);
        default:
            return 0;
    }
}

// A scalar of type t at p as a double (integers exactly).
[[gnu::always_inline]] inline double load_real(const char* p, Type t, bool big_endian) {
    if (t == Type::f32) return double(scan::load<float>(p, big_endian));
    if (t == Type::f64) return scan::load<double>(p, big_endian);
    return double(load_int(p, t, big_endian));
}

// Reads a binary body in either byte order.
struct BinarySource {
    const char* data;
    size_t size;
    size_t pos;
    bool big_endian;
    const std::string& name;
    const Element* el = nullptr;
    uint64_t index = 0;
    size_t mark = 0;  // where the value being read starts

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(name + ": byte " + str(mark) + ": " + el->name + " " + str(index) + ": " +
                         what);
    }
    size_t bytes_left() const { return size - pos; }
    size_t min_index_bytes = 1;

    void begin_record() {}
    void end_record() {}
    void need(uint64_t n) {
        mark = pos;
        if (size - pos < n) fail("truncated (file ends)");
    }
    int64_t read_int(Type t, const Property&) {
        need(type_size(t));
        const char* p = data + pos;
        pos += type_size(t);
        return load_int(p, t, big_endian);  // float types are rejected in the header
    }
    double read_real(Type t, const Property& p) {
        if (is_integer(t)) return double(read_int(t, p));
        need(type_size(t));
        const double v = load_real(data + pos, t, big_endian);
        pos += type_size(t);
        if (!std::isfinite(v)) fail("property " + quoted(p.name) + " is not a finite number");
        return v;
    }
    void skip(const Property& p) {
        if (!p.list) {
            need(type_size(p.type));
            pos += type_size(p.type);
            return;
        }
        int64_t n = read_int(p.count_type, p);
        if (n < 0)
            fail("property " + quoted(p.name) + ": negative list length " + std::to_string(n));
        uint64_t item = type_size(p.type);
        mark = pos;
        if (uint64_t(n) > (size - pos) / item)
            fail("property " + quoted(p.name) + ": list of " + str(uint64_t(n)) +
                 " items is truncated (file ends)");
        pos += size_t(n) * item;
    }
    void finish() {}  // trailing bytes after the payload are ignored
};

template <typename Src>
void read_vertices(const Header& h, Src& src, Mesh& m) {
    const Element& e = *src.el;
    for (uint64_t i = 0; i < e.count; ++i) {
        src.index = i;
        src.begin_record();
        float* pos = m.positions.data() + 3 * i;
        float* col = h.colors ? m.colors.data() + 4 * i : nullptr;
        float* uv = h.uvs ? m.uvs.data() + 2 * i : nullptr;
        for (const Property& p : e.props) {
            if (p.role == Role::skip) {
                src.skip(p);
                continue;
            }
            double v = src.read_real(p.type, p);
            int k = int(p.role) - int(Role::x);
            if (p.role <= Role::z) {
                if (std::fabs(v) > FLT_MAX)
                    src.fail("coordinate " + p.name + " = " + std::to_string(v) +
                             " does not fit float");
                pos[k] = float(v);
            } else if (p.role == Role::u || p.role == Role::v) {
                if (!std::isfinite(v) || std::fabs(v) > FLT_MAX)
                    src.fail("texture coordinate " + p.name + " = " + std::to_string(v) +
                             " is not a finite float");
                uv[p.role == Role::u ? 0 : 1] = float(v);
            } else {
                if (is_integer(p.type)) v /= double(type_max(p.type));
                col[k - 3] = float(std::fmin(1.0, std::fmax(0.0, v)));
            }
        }
        src.end_record();
    }
}

template <typename Src>
void read_faces(const Header& h, Src& src, Mesh& m) {
    const Element& e = *src.el;
    const uint64_t vcount = m.vertex_count();
    for (uint64_t i = 0; i < e.count; ++i) {
        src.index = i;
        src.begin_record();
        size_t corners = 0, corner_values = 0;
        bool had_uvs = false;
        for (const Property& p : e.props) {
            if (p.role == Role::corner_uv) {
                int64_t n = src.read_int(p.count_type, p);
                if (n < 0 || uint64_t(n) > src.bytes_left())
                    src.fail("texcoord list of " + std::to_string(n) + " values");
                corner_values = size_t(n);
                had_uvs = true;
                for (int64_t k = 0; k < n; ++k) {
                    double v = src.read_real(p.type, p);
                    if (!std::isfinite(v) || std::fabs(v) > FLT_MAX)
                        src.fail("texture coordinate " + std::to_string(v) +
                                 " is not a finite float");
                    m.corner_uvs.push_back(float(v));
                }
                continue;
            }
            if (p.role == Role::texnumber) {
                int64_t t = src.read_int(p.type, p);
                const size_t textures = std::max<size_t>(1, h.textures.size());
                if (t < 0 || uint64_t(t) >= textures)
                    src.fail("texnumber " + std::to_string(t) + " out of range (" +
                             std::to_string(h.textures.size()) + " TextureFile comments)");
                if (i == 0 && uint64_t(t) < h.textures.size()) m.texture = h.textures[size_t(t)];
                if (h.textures.size() >= 2) m.face_materials.push_back(uint32_t(t));
                continue;
            }
            if (p.role != Role::indices) {
                src.skip(p);
                continue;
            }
            int64_t n = src.read_int(p.count_type, p);
            if (n < 3) src.fail("has " + std::to_string(n) + " vertices, a face needs at least 3");
            if (uint64_t(n) > vcount)
                src.fail("has " + str(uint64_t(n)) + " vertices, more than the " + str(vcount) +
                         " in the file");
            if (m.face_indices.size() + uint64_t(n) > UINT32_MAX)
                src.fail("too many face indices in total");
            if (i == 0) {
                // Sized from the first face; bounded by what the rest of the file can hold.
                uint64_t guess = e.count * uint64_t(n);
                uint64_t room = src.bytes_left() / src.min_index_bytes + uint64_t(n);
                m.face_indices.reserve(size_t(std::min(guess, room)));
            }
            for (int64_t k = 0; k < n; ++k) {
                int64_t v = src.read_int(p.type, p);
                if (v < 0) src.fail("negative vertex index " + std::to_string(v));
                if (uint64_t(v) >= vcount)
                    src.fail("vertex index " + std::to_string(v) + " out of range (" + str(vcount) +
                             " vertices)");
                m.face_indices.push_back(uint32_t(v));
            }
        }
        corners = m.face_indices.size() - m.face_offsets.back();
        if (h.corner_uvs && (!had_uvs || corner_values != 2 * corners))
            src.fail("texcoord list of " + std::to_string(corner_values) +
                     " values, expected 2 x " + std::to_string(corners) + " corners");
        m.face_offsets.push_back(uint32_t(m.face_indices.size()));
        src.end_record();
    }
}

// The fast paths of a binary body: the records of the common layouts read in one loop, with
// the bounds checked once for the element and every value checked as read_vertices and
// read_faces check it. They give exactly what those give, or false at the first thing those
// would refuse (or a layout they do not handle), and the general reader then reads the
// element again from its start, for the message.
template <typename Src>
bool read_vertices_fast(const Header&, Src&, Mesh&) {
    return false;  // ASCII
}

bool read_vertices_fast(const Header& h, BinarySource& src, Mesh& m) {
    const Element& e = *src.el;
    struct Field {
        size_t offset;
        Type type;
        Role role;
    };
    std::vector<Field> fields;
    size_t stride = 0;
    for (const Property& p : e.props) {
        if (p.list) return false;
        if (p.role != Role::skip) fields.push_back({stride, p.type, p.role});
        stride += type_size(p.type);
    }
    if (stride == 0 || e.count > src.bytes_left() / stride) return false;
    const char* records = src.data + src.pos;
    for (size_t i = 0; i < size_t(e.count); ++i) {
        const char* record = records + i * stride;
        float* pos = m.positions.data() + 3 * i;
        float* col = h.colors ? m.colors.data() + 4 * i : nullptr;
        float* uv = h.uvs ? m.uvs.data() + 2 * i : nullptr;
        for (const Field& f : fields) {
            double v = load_real(record + f.offset, f.type, src.big_endian);
            if (!std::isfinite(v)) return false;
            if (f.role <= Role::z) {
                if (std::fabs(v) > FLT_MAX) return false;
                pos[int(f.role) - int(Role::x)] = float(v);
            } else if (f.role == Role::u || f.role == Role::v) {
                if (std::fabs(v) > FLT_MAX) return false;
                uv[f.role == Role::u ? 0 : 1] = float(v);
            } else if (f.type == Type::u8 || f.type == Type::u16 || f.type == Type::u32) {
                // In [0, 1] already, where the clamp below changes nothing.
                col[int(f.role) - int(Role::red)] = float(v / double(type_max(f.type)));
            } else {
                if (is_integer(f.type)) v /= double(type_max(f.type));
                col[int(f.role) - int(Role::red)] = float(std::fmin(1.0, std::fmax(0.0, v)));
            }
        }
    }
    src.pos += size_t(e.count) * stride;
    return true;
}

template <typename Src>
bool read_faces_fast(const Header&, Src&, Mesh&) {
    return false;  // ASCII
}

// Faces of one property, a list of int or uint vertex indices (Blender's, MakeHuman's): a
// first pass over the counts sizes the arrays, a second fills them.
bool read_faces_fast(const Header&, BinarySource& src, Mesh& m) {
    const Element& e = *src.el;
    if (e.props.size() != 1 || !e.props[0].list || e.props[0].role != Role::indices) return false;
    const Property& p = e.props[0];
    if (p.type != Type::i32 && p.type != Type::u32) return false;
    const size_t count_size = type_size(p.count_type);
    const uint64_t vcount = m.vertex_count();
    const char* data = src.data;
    const bool be = src.big_endian, signed_indices = p.type == Type::i32;
    if (m.face_offsets.size() != 1 || !m.face_indices.empty()) return false;
    uint64_t total = 0;
    size_t pos = src.pos;
    for (uint64_t i = 0; i < e.count; ++i) {
        if (src.size - pos < count_size) return false;
        const double count = load_real(data + pos, p.count_type, be);
        pos += count_size;
        if (count < 3 || count > double(vcount)) return false;
        const size_t n = size_t(count);
        if (n > (src.size - pos) / 4) return false;
        pos += 4 * n;
        total += n;
    }
    if (total > UINT32_MAX) return false;
    m.face_offsets.resize(size_t(e.count) + 1);
    m.face_indices.resize(size_t(total));
    uint32_t* offsets = m.face_offsets.data();
    uint32_t* indices = m.face_indices.data();
    uint32_t at = 0;
    pos = src.pos;
    for (uint64_t i = 0; i < e.count; ++i) {
        const size_t n = size_t(load_real(data + pos, p.count_type, be));
        pos += count_size;
        for (size_t k = 0; k < n; ++k, pos += 4) {
            int64_t v = signed_indices ? int64_t(scan::load<int32_t>(data + pos, be))
                                       : int64_t(scan::load<uint32_t>(data + pos, be));
            if (v < 0 || uint64_t(v) >= vcount) {
                m.face_indices.clear();
                m.face_offsets.resize(1);
                return false;
            }
            indices[at++] = uint32_t(v);
        }
        offsets[i + 1] = at;
    }
    src.pos = pos;
    return true;
}

template <typename Src>
void read_body(const Header& h, Src& src, Mesh& m) {
    for (size_t ei = 0; ei < h.elements.size(); ++ei) {
        const Element& e = h.elements[ei];
        src.el = &e;
        if (e.props.empty()) continue;  // records of nothing: no bytes, no values
        if (int(ei) == h.vertex) {
            if (!read_vertices_fast(h, src, m)) read_vertices(h, src, m);
        } else if (int(ei) == h.face) {
            if (!read_faces_fast(h, src, m)) read_faces(h, src, m);
        } else {
            for (uint64_t i = 0; i < e.count; ++i) {
                src.index = i;
                src.begin_record();
                for (const Property& p : e.props) src.skip(p);
                src.end_record();
            }
        }
    }
    src.finish();
}

}  // namespace

Mesh parse_ply(const char* data, size_t size, const std::string& name) {
    Header h = parse_header(data, size, name);
    Mesh m;
    m.warnings = std::move(h.warnings);
    uint64_t vcount = h.vertex >= 0 ? h.elements[size_t(h.vertex)].count : 0;
    uint64_t fcount = h.face >= 0 ? h.elements[size_t(h.face)].count : 0;
    m.positions.resize(size_t(3 * vcount));
    if (h.colors) m.colors.assign(size_t(4 * vcount), 1.0f);
    if (h.uvs) m.uvs.resize(size_t(2 * vcount));
    if (!h.textures.empty()) m.texture = h.textures.front();  // texnumber of face 0 may change it
    if (fcount > 0) {
        m.face_offsets.reserve(size_t(fcount + 1));
        m.face_offsets.push_back(0);
    }
    if (h.format == Format::ascii) {
        AsciiSource src{scan::Cursor{data + h.body, data + size, h.body_line, false}, name};
        read_body(h, src, m);
    } else {
        BinarySource src{data, size, h.body, h.format == Format::binary_be, name};
        src.min_index_bytes = 1;
        if (h.face >= 0)
            for (const Property& p : h.elements[size_t(h.face)].props)
                if (p.role == Role::indices) src.min_index_bytes = type_size(p.type);
        read_body(h, src, m);
    }
    // Several TextureFile comments and faces whose texnumber picks among them: a material
    // per texture (named after it), those the faces use kept.
    if (h.textures.size() >= 2 && !m.face_materials.empty()) {
        for (const std::string& t : h.textures) m.materials.push_back({t, {}, t});
        compact_materials(m);
    } else {
        m.face_materials.clear();
    }
    return m;
}

}  // namespace kb

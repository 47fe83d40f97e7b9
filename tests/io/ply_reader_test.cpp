// Tests io/ply_reader.cpp on PLY bytes generated here: every type spelling, the three
// formats, real-world layouts (Blender, extra elements, CRLF headers) and hostile input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "io/mesh_reader.h"

namespace kb {
namespace {

enum class Fmt { ascii, le, be };

const char* format_line(Fmt f) {
    return f == Fmt::ascii ? "format ascii 1.0\n"
           : f == Fmt::le  ? "format binary_little_endian 1.0\n"
                           : "format binary_big_endian 1.0\n";
}

struct TypeInfo {
    const char* name;
    int size;
    bool integer;
    bool is_signed;
};
const TypeInfo kTypes[] = {
    {"char", 1, true, true},     {"int8", 1, true, true},     {"uchar", 1, true, false},
    {"uint8", 1, true, false},   {"short", 2, true, true},    {"int16", 2, true, true},
    {"ushort", 2, true, false},  {"uint16", 2, true, false},  {"int", 4, true, true},
    {"int32", 4, true, true},    {"uint", 4, true, false},    {"uint32", 4, true, false},
    {"float", 4, false, true},   {"float32", 4, false, true}, {"double", 8, false, true},
    {"float64", 8, false, true},
};
const TypeInfo& type_info(std::string_view name) {
    for (const TypeInfo& t : kTypes)
        if (name == t.name) return t;
    throw std::logic_error("no such type");
}

// Appends one value of a PLY type: a token for ascii, its bytes for binary.
void put(std::string& out, Fmt fmt, std::string_view type, double v) {
    const TypeInfo& t = type_info(type);
    if (fmt == Fmt::ascii) {
        char buf[64];
        if (t.integer)
            std::snprintf(buf, sizeof buf, "%lld ", static_cast<long long>(v));
        else
            std::snprintf(buf, sizeof buf, "%.9g ", v);
        out += buf;
        return;
    }
    unsigned char b[8];
    if (!t.integer && t.size == 4) {
        float f = float(v);
        std::memcpy(b, &f, 4);
    } else if (!t.integer) {
        std::memcpy(b, &v, 8);
    } else {
        int64_t i = static_cast<int64_t>(v);
        std::memcpy(b, &i, 8);  // little-endian host: the low bytes come first
    }
    if (fmt == Fmt::be)
        for (int i = 0; i < t.size / 2; ++i) std::swap(b[i], b[t.size - 1 - i]);
    out.append(reinterpret_cast<const char*>(b), size_t(t.size));
}

// A PLY file under construction: header lines, then body values.
struct Ply {
    Fmt fmt;
    std::string head;
    std::string body;
    explicit Ply(Fmt f) : fmt(f), head(std::string("ply\n") + format_line(f)) {}
    Ply& h(const std::string& line) {
        head += line + "\n";
        return *this;
    }
    Ply& v(std::string_view type, double x) {
        put(body, fmt, type, x);
        return *this;
    }
    Ply& row() {
        if (fmt == Fmt::ascii) body += "\n";
        return *this;
    }
    std::string bytes() const { return head + "end_header\n" + body; }
};

Mesh parse(const std::string& bytes, const std::string& name = "t.ply") {
    return parse_ply(bytes.data(), bytes.size(), name);
}

// The InputError message, or a test failure when the bytes load.
std::string error_of(const std::string& bytes, const std::string& name = "bad.ply") {
    // An exactly sized heap copy, so that the sanitizers see any read past the end.
    std::unique_ptr<char[]> copy(new char[bytes.size() + 1]);
    std::memcpy(copy.get(), bytes.data(), bytes.size());
    try {
        parse_ply(copy.get(), bytes.size(), name);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "loaded without an error";
    return {};
}

bool has(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

// Writes a unit square as two faces (a triangle and a quad share an edge) after the vertices.
void square_faces(Ply& p, const char* ct, const char* it) {
    p.v(ct, 3).v(it, 0).v(it, 1).v(it, 2).row();
    p.v(ct, 4).v(it, 0).v(it, 2).v(it, 3).v(it, 4).row();
}

const std::vector<uint32_t> kSquareOffsets = {0, 3, 7};
const std::vector<uint32_t> kSquareIndices = {0, 1, 2, 0, 2, 3, 4};

TEST(PlyReader, EveryCoordinateTypeInEveryFormat) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le, Fmt::be})
        for (const TypeInfo& t : kTypes) {
            SCOPED_TRACE(std::string(t.name) + " format " + std::to_string(int(fmt)));
            Ply p(fmt);
            p.h("element vertex 5");
            for (const char* c : {"x", "y", "z"}) p.h(std::string("property ") + t.name + " " + c);
            p.h("element face 2").h("property list uchar int vertex_indices");
            const double base = t.is_signed ? -3 : 0;
            const double frac = t.integer ? 0 : 0.25;
            for (int i = 0; i < 5; ++i)
                p.v(t.name, base + i + frac).v(t.name, 2 * i).v(t.name, 100).row();
            square_faces(p, "uchar", "int");
            Mesh m = parse(p.bytes());
            ASSERT_EQ(m.vertex_count(), 5u);
            for (int i = 0; i < 5; ++i) {
                EXPECT_EQ(m.positions[3 * i], float(base + i + frac));
                EXPECT_EQ(m.positions[3 * i + 1], float(2 * i));
                EXPECT_EQ(m.positions[3 * i + 2], 100.0f);
            }
            EXPECT_EQ(m.face_offsets, kSquareOffsets);
            EXPECT_EQ(m.face_indices, kSquareIndices);
            EXPECT_FALSE(m.has_colors());
        }
}

TEST(PlyReader, EveryListCountAndIndexType) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le, Fmt::be})
        for (const TypeInfo& ct : kTypes)
            for (const TypeInfo& it : kTypes) {
                if (!ct.integer || !it.integer) continue;
                SCOPED_TRACE(std::string(ct.name) + " " + it.name);
                Ply p(fmt);
                p.h("element vertex 5").h("property float x").h("property float y");
                p.h("property float z").h("element face 2");
                p.h(std::string("property list ") + ct.name + " " + it.name + " vertex_index");
                for (int i = 0; i < 5; ++i) p.v("float", i).v("float", 0).v("float", 0).row();
                square_faces(p, ct.name, it.name);
                Mesh m = parse(p.bytes());
                EXPECT_EQ(m.face_offsets, kSquareOffsets);
                EXPECT_EQ(m.face_indices, kSquareIndices);
            }
}

// What Blender's PLY exporter writes.
Ply blender_ply(Fmt fmt) {
    Ply p(fmt);
    p.h("comment Created by Blender 4.1.0 - www.blender.org").h("element vertex 4");
    for (const char* n : {"x", "y", "z", "nx", "ny", "nz", "s", "t"})
        p.h(std::string("property float ") + n);
    for (const char* n : {"red", "green", "blue", "alpha"}) p.h(std::string("property uchar ") + n);
    p.h("element face 1").h("property list uchar uint vertex_indices");
    for (int i = 0; i < 4; ++i) {
        p.v("float", i).v("float", 1.5).v("float", -2);
        p.v("float", 0).v("float", 0).v("float", 1).v("float", 0.5).v("float", 0.5);
        p.v("uchar", 255).v("uchar", 0).v("uchar", 51 * i).v("uchar", 102).row();
    }
    p.v("uchar", 4).v("uint", 3).v("uint", 2).v("uint", 1).v("uint", 0).row();
    return p;
}

TEST(PlyReader, BlenderLayoutWithUcharColours) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le, Fmt::be}) {
        Mesh m = parse(blender_ply(fmt).bytes());
        ASSERT_EQ(m.vertex_count(), 4u);
        ASSERT_TRUE(m.has_colors());
        for (int i = 0; i < 4; ++i) {
            EXPECT_EQ(m.positions[3 * i], float(i));
            EXPECT_EQ(m.positions[3 * i + 1], 1.5f);
            EXPECT_EQ(m.positions[3 * i + 2], -2.0f);
            EXPECT_FLOAT_EQ(m.colors[4 * i], 1.0f);
            EXPECT_FLOAT_EQ(m.colors[4 * i + 1], 0.0f);
            EXPECT_FLOAT_EQ(m.colors[4 * i + 2], 0.2f * float(i));
            EXPECT_FLOAT_EQ(m.colors[4 * i + 3], 0.4f);
        }
        EXPECT_EQ(m.face_indices, (std::vector<uint32_t>{3, 2, 1, 0}));
    }
}

// Texture coordinates in every spelling exporters write, any numeric type, every format;
// the texture named by "comment TextureFile" (spaces in the name kept).
TEST(PlyReader, TextureCoordinatesInEverySpellingAndTheTextureFile) {
    const char* spellings[][2] = {
        {"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
    for (Fmt fmt : {Fmt::ascii, Fmt::le, Fmt::be})
        for (auto& names : spellings)
            for (const char* type : {"float", "double"}) {
                Ply p(fmt);
                p.h("comment TextureFile skin map.png").h("element vertex 3");
                p.h("property float x").h("property float y").h("property float z");
                p.h(std::string("property ") + type + " " + names[0]);
                p.h(std::string("property ") + type + " " + names[1]);
                p.h("element face 1").h("property list uchar int vertex_indices");
                for (int i = 0; i < 3; ++i)
                    p.v("float", i)
                        .v("float", 0)
                        .v("float", 0)
                        .v(type, 0.25 * i)
                        .v(type, 1 - 0.5 * i)
                        .row();
                p.v("uchar", 3).v("int", 0).v("int", 1).v("int", 2).row();
                Mesh m = parse(p.bytes());
                std::string what = std::string(names[0]) + " " + type;
                ASSERT_EQ(m.uvs.size(), 6u) << what;
                EXPECT_EQ(m.uvs[2], 0.25f) << what;
                EXPECT_EQ(m.uvs[5], 0.0f) << what;
                EXPECT_EQ(m.texture, "skin map.png") << what;
            }
    // Only one of the pair: no texture coordinates; a NaN coordinate: an error naming it.
    Ply half(Fmt::ascii);
    half.h("element vertex 1").h("property float x").h("property float y").h("property float z");
    half.h("property float s").v("float", 0).v("float", 0).v("float", 0).v("float", 0.5).row();
    EXPECT_FALSE(parse(half.bytes()).has_uvs());
    Ply nan(Fmt::le);
    nan.h("element vertex 1").h("property float x").h("property float y").h("property float z");
    nan.h("property float s").h("property float t");
    nan.v("float", 0).v("float", 0).v("float", 0).v("float", 0.5).v("float", NAN);
    EXPECT_TRUE(has(error_of(nan.bytes()), "vertex 0")) << error_of(nan.bytes());
    EXPECT_TRUE(has(error_of(nan.bytes()), "\"t\"")) << error_of(nan.bytes());
}

// MeshLab's layout: per-corner "texcoord" lists on the face element and "texnumber" choosing
// among the TextureFile comments; lists of the wrong length and texnumbers out of range are
// errors naming the face.
TEST(PlyReader, MeshLabPerCornerTexcoordAndTexnumber) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le, Fmt::be}) {
        auto file = [&](int texnumber, int extra_values) {
            Ply p(fmt);
            p.h("comment TextureFile a.png").h("comment TextureFile b.jpg").h("element vertex 4");
            p.h("property float x").h("property float y").h("property float z");
            p.h("element face 2").h("property list uchar int vertex_indices");
            p.h("property list uchar float texcoord").h("property int texnumber");
            for (int i = 0; i < 4; ++i) p.v("float", i & 1).v("float", i >> 1).v("float", 0).row();
            p.v("uchar", 3).v("int", 0).v("int", 1).v("int", 3);
            p.v("uchar", 6 + extra_values);
            for (int k = 0; k < 6 + extra_values; ++k) p.v("float", 0.125 * k);
            p.v("int", texnumber).row();
            p.v("uchar", 3).v("int", 0).v("int", 3).v("int", 2);
            p.v("uchar", 6).v("float", 0.9).v("float", 0.1).v("float", 0.5).v("float", 0.5);
            p.v("float", 0).v("float", 1).v("int", texnumber).row();
            return p.bytes();
        };
        Mesh m = parse(file(1, 0));
        ASSERT_EQ(m.corner_uvs.size(), 12u);
        EXPECT_EQ(m.corner_uvs[5], 0.625f);
        EXPECT_EQ(m.corner_uvs[6], 0.9f);
        EXPECT_EQ(m.texture, "b.jpg");
        EXPECT_EQ(parse(file(0, 0)).texture, "a.png");
        EXPECT_TRUE(
            has(error_of(file(0, 2)), "face 0: texcoord list of 8 values, expected 2 x 3 corners"))
            << error_of(file(0, 2));
        EXPECT_TRUE(
            has(error_of(file(2, 0)), "face 0: texnumber 2 out of range (2 TextureFile comments)"))
            << error_of(file(2, 0));
    }
}

TEST(PlyReader, FloatAndWideIntegerColours) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le}) {
        Ply p(fmt);
        p.h("element vertex 3").h("property float x").h("property float y").h("property float z");
        p.h("property float diffuse_red")
            .h("property double diffuse_green")
            .h("property ushort diffuse_blue");
        const double reds[] = {1.5, -0.25, 0.5};
        for (int i = 0; i < 3; ++i)
            p.v("float", 0)
                .v("float", 0)
                .v("float", 0)
                .v("float", reds[i])
                .v("double", 0.75)
                .v("ushort", i == 0 ? 65535 : 0)
                .row();
        Mesh m = parse(p.bytes());
        ASSERT_TRUE(m.has_colors());
        EXPECT_EQ(m.colors[0], 1.0f);  // clamped
        EXPECT_EQ(m.colors[4], 0.0f);  // clamped
        EXPECT_EQ(m.colors[8], 0.5f);
        EXPECT_EQ(m.colors[1], 0.75f);
        EXPECT_EQ(m.colors[2], 1.0f);  // 65535 / 65535
        EXPECT_EQ(m.colors[6], 0.0f);
        for (int i = 0; i < 3; ++i) EXPECT_EQ(m.colors[4 * i + 3], 1.0f);  // no alpha: opaque
        EXPECT_EQ(m.face_count(), 0u);
    }
}

TEST(PlyReader, IncompleteColoursAreNotColours) {
    Ply p(Fmt::ascii);
    p.h("element vertex 1").h("property float x").h("property float y").h("property float z");
    p.h("property uchar red").h("property uchar alpha");
    p.v("float", 1).v("float", 2).v("float", 3).v("uchar", 9).v("uchar", 9).row();
    Mesh m = parse(p.bytes());
    EXPECT_FALSE(m.has_colors());
    EXPECT_EQ(m.positions, (std::vector<float>{1, 2, 3}));
}

TEST(PlyReader, SkipsOtherElementsAndProperties) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le, Fmt::be}) {
        Ply p(fmt);
        p.h("obj_info made by a test").h("element material 2").h("property uchar ambient_red");
        p.h("property list ushort double weights");
        p.h("element vertex 5").h("property double confidence").h("property float x");
        p.h("property list uint8 int32 test_values").h("property float y").h("property float z");
        p.h("property float intensity");
        p.h("element edge 2").h("property int vertex1").h("property int vertex2");
        p.h("element face 2").h("property uchar flags").h("property list uchar int vertex_indices");
        p.h("property list uchar float texcoord")
            .h("property uchar red")
            .h("property uint faceIndex");
        p.h("element tail 1").h("property list int short junk");
        p.v("uchar", 1).v("ushort", 2).v("double", 0.5).v("double", 1e300).row();
        p.v("uchar", 3).v("ushort", 0).row();
        for (int i = 0; i < 5; ++i) {
            p.v("double", 0.9).v("float", i).v("uint8", i);
            for (int k = 0; k < i; ++k) p.v("int32", -k);
            p.v("float", 2 * i).v("float", 3 * i).v("float", 0.1).row();
        }
        p.v("int", 0).v("int", 1).row().v("int", 1).v("int", 2).row();
        const int sizes[] = {3, 4};
        const int idx[] = {0, 1, 2, 0, 2, 3, 4};
        for (int f = 0, k = 0; f < 2; ++f) {
            p.v("uchar", 7).v("uchar", sizes[f]);
            for (int j = 0; j < sizes[f]; ++j) p.v("int", idx[k++]);
            p.v("uchar", 2 * sizes[f]);  // MeshLab's per-corner UVs: read, 2 per corner
            for (int j = 0; j < 2 * sizes[f]; ++j) p.v("float", 0.5);
            p.v("uchar", 200).v("uint", f).row();
        }
        p.v("int", 3).v("short", 1).v("short", 2).v("short", 3).row();
        Mesh m = parse(p.bytes());
        ASSERT_EQ(m.vertex_count(), 5u);
        for (int i = 0; i < 5; ++i) {
            EXPECT_EQ(m.positions[3 * i], float(i));
            EXPECT_EQ(m.positions[3 * i + 1], float(2 * i));
            EXPECT_EQ(m.positions[3 * i + 2], float(3 * i));
        }
        EXPECT_EQ(m.face_offsets, kSquareOffsets);
        EXPECT_EQ(m.face_indices, kSquareIndices);
        EXPECT_FALSE(m.has_colors());
        EXPECT_EQ(m.corner_uvs, std::vector<float>(14, 0.5f));
    }
}

TEST(PlyReader, CrlfHeaderAndPayloadStartingWithNewlineByte) {
    // x of vertex 0 has the bit pattern 0x3f80000a: its first little-endian byte is '\n'.
    uint32_t bits = 0x3f80000a;
    float x0;
    std::memcpy(&x0, &bits, 4);
    for (bool crlf : {false, true}) {
        Ply p(Fmt::le);
        p.h("element vertex 5").h("property float x").h("property float y").h("property float z");
        p.h("element face 2").h("property list uchar int vertex_indices");
        for (int i = 0; i < 5; ++i) p.v("float", i == 0 ? x0 : i).v("float", 1).v("float", 2);
        square_faces(p, "uchar", "int");
        std::string head = p.head + "end_header\n";
        if (crlf) {
            std::string h2;
            for (char c : head) h2 += c == '\n' ? std::string("\r\n") : std::string(1, c);
            head = h2;
        }
        ASSERT_EQ(p.body[0], '\n');
        Mesh m = parse(head + p.body);
        ASSERT_EQ(m.vertex_count(), 5u);
        EXPECT_EQ(m.positions[0], x0);
        EXPECT_EQ(m.positions[3], 1.0f);
        EXPECT_EQ(m.face_indices, kSquareIndices);
    }
}

TEST(PlyReader, CrlfAsciiAndTrailingHeaderWhitespace) {
    std::string s =
        "ply\r\nformat ascii 1.0   \r\ncomment x\r\nelement vertex 3 \t\r\nproperty float32 x\r\n"
        "property float32 y  \r\nproperty float32 z\r\nelement face 1\r\n"
        "property list uint8 int32 vertex_index \r\nend_header  \r\n"
        "0 0 0\r\n1 0 0 \r\n0 1 0\r\n3 0 1 2\r\n";
    Mesh m = parse(s);
    EXPECT_EQ(m.positions, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
    EXPECT_EQ(m.face_indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(PlyReader, KeepsPolygonsOfEverySizeAndRepeatedIndices) {
    for (Fmt fmt : {Fmt::ascii, Fmt::be}) {
        Ply p(fmt);
        p.h("element vertex 8").h("property float x").h("property float y").h("property float z");
        p.h("element face 4").h("property list uchar ushort vertex_indices");
        for (int i = 0; i < 8; ++i) p.v("float", i).v("float", 0).v("float", 0).row();
        const std::vector<std::vector<int>> faces = {
            {0, 1, 2}, {0, 1, 2, 3}, {7, 6, 5, 4, 3, 2, 1, 0}, {1, 1, 2}};
        std::vector<uint32_t> offsets = {0}, indices;
        for (const auto& f : faces) {
            p.v("uchar", double(f.size()));
            for (int i : f) {
                p.v("ushort", i);
                indices.push_back(uint32_t(i));
            }
            p.row();
            offsets.push_back(uint32_t(indices.size()));
        }
        Mesh m = parse(p.bytes());
        EXPECT_EQ(m.face_offsets, offsets);
        EXPECT_EQ(m.face_indices, indices);
    }
}

TEST(PlyReader, PointCloudsAndEmptyMeshes) {
    Ply p(Fmt::ascii);
    p.h("element vertex 2").h("property float x").h("property float y").h("property float z");
    p.v("float", 1)
        .v("float", 2)
        .v("float", 3)
        .row()
        .v("float", 4)
        .v("float", 5)
        .v("float", 6)
        .row();
    Mesh m = parse(p.bytes());
    EXPECT_EQ(m.vertex_count(), 2u);
    EXPECT_EQ(m.face_count(), 0u);
    EXPECT_TRUE(m.face_offsets.empty());

    Mesh empty = parse("ply\nformat ascii 1.0\nend_header\n");
    EXPECT_EQ(empty.vertex_count(), 0u);
    EXPECT_EQ(empty.face_count(), 0u);

    Ply zero(Fmt::le);
    zero.h("element vertex 0").h("property float x").h("property float y").h("property float z");
    zero.h("element face 0").h("property list uchar int vertex_indices");
    EXPECT_EQ(parse(zero.bytes()).vertex_count(), 0u);
}

TEST(PlyReader, FaceElementBeforeVertexElement) {
    Ply p(Fmt::le);
    p.h("element face 2").h("property list uchar uint vertex_indices");
    p.h("element vertex 5").h("property double x").h("property double y").h("property double z");
    square_faces(p, "uchar", "uint");
    for (int i = 0; i < 5; ++i) p.v("double", i).v("double", -i).v("double", 0.5);
    Mesh m = parse(p.bytes());
    EXPECT_EQ(m.face_indices, kSquareIndices);
    EXPECT_EQ(m.positions[12], 4.0f);
    EXPECT_EQ(m.positions[13], -4.0f);
}

TEST(PlyReader, FreeTextHeaderLineBeforeElementsIsReadAsComment) {
    // Blender 2.4x wrote "Created by Blender3D ..." without the comment keyword.
    std::string s =
        "ply\nformat ascii 1.0\nCreated by Blender3D 247 - www.blender.org\nelement vertex 1\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
    EXPECT_EQ(parse(s).positions, (std::vector<float>{1, 2, 3}));
}

TEST(PlyReader, TrailingBytesAfterBinaryPayloadAreIgnored) {
    Ply p(Fmt::le);
    p.h("element vertex 1").h("property float x").h("property float y").h("property float z");
    p.v("float", 1).v("float", 2).v("float", 3);
    EXPECT_EQ(parse(p.bytes() + "\n\n\x01").positions, (std::vector<float>{1, 2, 3}));
}

// ---- Hostile input: each must be an InputError naming the file and the place.

const char* kXyz = "property float x\nproperty float y\nproperty float z";

TEST(PlyReader, RejectsBrokenHeaders) {
    struct Case {
        std::string bytes;
        std::vector<std::string> parts;
    };
    const std::string fa = "ply\nformat ascii 1.0\n";
    const std::vector<Case> cases = {
        {"", {"bad.ply: ", "empty"}},
        {"PLY\n", {"bad.ply: ", "not a PLY file"}},
        {fa + "property float x\nend_header\n",
         {"bad.ply: header line 3: ", "property before any element"}},
        {fa + "element vertex 1\n" + kXyz + "\n", {"bad.ply: ", "no end_header"}},
        {fa + "element vertex 1\nproperty float x\nproperty flot y\nend_header\n",
         {"bad.ply: header line 5: ", "unknown property type \"flot\""}},
        {"ply\nformat ascii\nend_header\n", {"header line 2"}},
        {"ply\nformat ascii 2.0\nend_header\n", {"header line 2", "version"}},
        {"ply\nformat binary 1.0\nend_header\n", {"header line 2", "unknown format"}},
        {"ply\nelement vertex 1\nend_header\n", {"header line 2", "before the format"}},
        {"ply\nend_header\n", {"no format line"}},
        {fa + "element vertex 1\n" + kXyz + "\nbogus line\nend_header\n",
         {"header line 7", "unknown header line"}},
        {fa + "element vertex 1\nproperty float x\nproperty float z\nend_header\n",
         {"header line 3", "no \"y\""}},
        {fa + "element vertex x\nend_header\n", {"header line 3", "count"}},
        {fa + "element vertex 1\n" + kXyz + "\nelement vertex 1\n" + kXyz + "\nend_header\n",
         {"header line 7", "second vertex"}},
        {fa + "element vertex 1\n" + kXyz + "\nproperty float x\nend_header\n",
         {"header line 7", "two properties named \"x\""}},
        {fa + "element face 1\nproperty int vertex_indices\nend_header\n",
         {"header line 3", "must be a list"}},
        {fa + "element face 1\nproperty list uchar float vertex_indices\nend_header\n",
         {"header line 3", "integer"}},
        {fa + "element face 1\nproperty list float int vertex_indices\nend_header\n",
         {"header line 4", "not an integer"}},
        {fa + "element face 1\nproperty uchar flags\nend_header\n", {"no vertex_indices"}},
        {fa + "element vertex 1\n" + kXyz + "\nend_header extra\n", {"header line 7"}},
        {fa + "element vertex 5000000000\n" + kXyz + "\nend_header\n", {"too large"}},
    };
    for (const Case& c : cases) {
        std::string msg = error_of(c.bytes);
        for (const std::string& part : c.parts)
            EXPECT_TRUE(has(msg, part)) << c.bytes << "\n-> " << msg;
    }
}

TEST(PlyReader, RejectsCountsTheFileCannotHold) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le, Fmt::be}) {
        Ply p(fmt);
        p.h("element vertex 4000000000").h(kXyz);
        p.v("float", 1).v("float", 2).v("float", 3).row();
        std::string msg = error_of(p.bytes());
        EXPECT_TRUE(has(msg, "bad.ply: header line 3: ")) << msg;
        EXPECT_TRUE(has(msg, "4000000000")) << msg;

        Ply f(fmt);
        f.h("element vertex 3")
            .h(kXyz)
            .h("element face 100000")
            .h("property list uchar int vertex_indices");
        for (int i = 0; i < 3; ++i) f.v("float", i).v("float", 0).v("float", 0).row();
        f.v("uchar", 3).v("int", 0).v("int", 1).v("int", 2).row();
        msg = error_of(f.bytes());
        EXPECT_TRUE(has(msg, "header line 7")) << msg;
    }
}

TEST(PlyReader, RejectsHugeListLengths) {
    for (Fmt fmt : {Fmt::ascii, Fmt::le}) {
        // 2^31 indices in one face of a 3-vertex mesh.
        Ply p(fmt);
        p.h("element vertex 3")
            .h(kXyz)
            .h("element face 1")
            .h("property list uint int vertex_indices");
        for (int i = 0; i < 3; ++i) p.v("float", i).v("float", 0).v("float", 0).row();
        p.v("uint", 2147483648.0).v("int", 0).v("int", 1).v("int", 2).row();
        std::string msg = error_of(p.bytes());
        EXPECT_TRUE(has(msg, "face 0: has 2147483648 vertices, more than the 3")) << msg;

        // The same length in a list keybake skips.
        Ply q(fmt);
        q.h("element vertex 1").h(kXyz).h("property list int float junk");
        q.v("float", 0).v("float", 0).v("float", 0).v("int", 2147483647).v("float", 1).row();
        msg = error_of(q.bytes());
        EXPECT_TRUE(has(msg, "vertex 0")) << msg;
        EXPECT_TRUE(has(msg, fmt == Fmt::ascii ? "line 9: vertex 0: the line ends" : "truncated"))
            << msg;

        Ply n(fmt);
        n.h("element vertex 1").h(kXyz).h("property list int float junk");
        n.v("float", 0).v("float", 0).v("float", 0).v("int", -5).row();
        EXPECT_TRUE(
            has(error_of(n.bytes()), "vertex 0: property \"junk\": negative list length -5"))
            << int(fmt);
    }
}

TEST(PlyReader, RejectsBadAsciiNumbers) {
    const std::string head = std::string("ply\nformat ascii 1.0\nelement vertex 3\n") + kXyz +
                             "\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    struct Case {
        std::string body;
        std::string where;
        std::string what;
    };
    const std::vector<Case> cases = {
        {"0 0 abc 1 2 3\n", "line 13: vertex 0:", "found \"abc\""},
        {"0 0 0 1 2 3\n1.0abc 0 0 1 2 3\n", "line 14: vertex 1:", "found \"1.0abc\""},
        {"nan 0 0 1 2 3\n", "line 13: vertex 0:", "\"nan\""},
        {"0 inf 0 1 2 3\n", "line 13: vertex 0:", "\"inf\""},
        {"0 0 -infinity 1 2 3\n", "line 13: vertex 0:", "\"-infinity\""},
        {"1e39 0 0 1 2 3\n", "line 13: vertex 0:", "does not fit float"},
        {"1e400 0 0 1 2 3\n", "line 13: vertex 0:", "\"1e400\""},
        {"0 0 0 256 0 0\n", "line 13: vertex 0:", "does not fit uchar"},
        {"0 0 0 -1 0 0\n", "line 13: vertex 0:", "does not fit uchar"},
        {"0 0 0 1.5 0 0\n", "line 13: vertex 0:", "expected an integer"},
        {"0 0 0 1 2\n", "line 13: vertex 0:", "the line ends before property \"blue\""},
        {"0 0 0 1 2 3 4\n", "line 13: vertex 0:", "unexpected \"4\""},
        {"0 0 0 1 2 3\n0 0 0 1 2 3\n0 0 0 1 2 3\n3 0 1 x\n", "line 16: face 0:", "found \"x\""},
        {"0 0 0 1 2 3\n0 0 0 1 2 3\n0 0 0 1 2 3\n3 0 1 -1\n",
         "line 16: face 0:", "negative vertex index -1"},
        {"0 0 0 1 2 3\n0 0 0 1 2 3\n0 0 0 1 2 3\n3 0 1 3\n",
         "line 16: face 0:", "vertex index 3 out of range (3 vertices)"},
        {"0 0 0 1 2 3\n0 0 0 1 2 3\n0 0 0 1 2 3\n2 0 1\n",
         "line 16: face 0:", "has 2 vertices, a face needs at least 3"},
        {"0 0 0 1 2 3\n0 0 0 1 2 3\n0 0 0 1 2 3\n0\n", "line 16: face 0:", "has 0 vertices"},
        {"0 0 0 1 2 3\n0 0 0 1 2 3\n0 0 0 1 2 3\n3 0 1\n", "line 16: face 0:", "line ends"},
        {"0 0 0 1 2 3\ncomment here\n0 0 0 1 2 3\n3 0 1 1\n", "line 14: vertex 1:", "\"comment\""},
    };
    for (const Case& c : cases) {
        // Padding keeps the body above the size the header promises; the error comes first.
        std::string msg = error_of(head + c.body + std::string(64, '\n'));
        EXPECT_TRUE(has(msg, "bad.ply: " + c.where)) << c.body << "-> " << msg;
        EXPECT_TRUE(has(msg, c.what)) << c.body << "-> " << msg;
    }
}

TEST(PlyReader, RejectsFaceCountLies) {
    const std::string head =
        std::string("ply\nformat ascii 1.0\nelement vertex 3\n") + kXyz +
        "\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
    // Long enough that the header's counts pass the size check.
    const std::string verts =
        "0.000000 0.000000 0.000000\n1.000000 0.000000 0.000000\n"
        "0.000000 1.000000 0.000000\n";
    std::string msg = error_of(head + verts + "3 0 1 2\n");
    EXPECT_TRUE(has(msg, "bad.ply: line 14: face 1: truncated")) << msg;
    msg = error_of(head + verts + "3 0 1 2\n3 0 1 2\n3 2 1 0\n");
    EXPECT_TRUE(has(msg, "bad.ply: line 15: unexpected \"3\" after the last element")) << msg;

    // Two faces declared, one octagon given: big enough for the size check, one face short.
    Ply b(Fmt::le);
    b.h("element vertex 8").h(kXyz).h("element face 2").h("property list uchar int vertex_indices");
    for (int i = 0; i < 24; ++i) b.v("float", i);
    b.v("uchar", 8);
    for (int i = 0; i < 8; ++i) b.v("int", i);
    msg = error_of(b.bytes());
    size_t body = b.head.size() + 11;
    EXPECT_TRUE(has(
        msg, "bad.ply: byte " + std::to_string(body + 96 + 33) + ": face 1: truncated (file ends)"))
        << msg;
}

TEST(PlyReader, RejectsBadBinaryValues) {
    for (Fmt fmt : {Fmt::le, Fmt::be}) {
        auto one = [&](double x, const char* type, double index) {
            Ply p(fmt);
            p.h("element vertex 3").h(std::string("property ") + type + " x").h("property float y");
            p.h("property float z").h("element face 1").h("property list uchar int vertex_indices");
            p.v(type, x).v("float", 0).v("float", 0);
            for (int i = 0; i < 2; ++i) p.v(type, 0).v("float", 0).v("float", 0);
            p.v("uchar", 3).v("int", 0).v("int", 1).v("int", index);
            return error_of(p.bytes());
        };
        const size_t body = std::string("ply\n").size() + std::strlen(format_line(fmt)) +
                            std::string(
                                "element vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\n"
                                "property list uchar int vertex_indices\nend_header\n")
                                .size();
        std::string msg = one(NAN, "float", 2);
        EXPECT_TRUE(has(msg, "bad.ply: byte " + std::to_string(body) + ": vertex 0:")) << msg;
        EXPECT_TRUE(has(msg, "not a finite number")) << msg;
        EXPECT_TRUE(has(one(INFINITY, "float", 2), "not a finite number"));
        msg = one(1e39, "double", 2);
        EXPECT_TRUE(has(msg, "vertex 0:")) << msg;
        EXPECT_TRUE(has(msg, "does not fit float")) << msg;
        msg = one(0, "float", -1);
        EXPECT_TRUE(has(msg, "byte " + std::to_string(body + 36 + 9) + ": face 0: negative"))
            << msg;
        msg = one(0, "float", 3);
        EXPECT_TRUE(has(msg, "face 0: vertex index 3 out of range (3 vertices)")) << msg;
    }
}

// A small binary PLY cut at every length must always be an InputError, never a crash.
TEST(PlyReader, TruncatedAtEveryByteOffset) {
    for (Fmt fmt : {Fmt::le, Fmt::be}) {
        Ply p(fmt);
        p.h("element vertex 5").h(kXyz).h("property uchar red").h("property uchar green");
        p.h("property uchar blue").h("property list uchar float junk");
        p.h("element face 2").h("property list uchar uint vertex_indices").h("property int flags");
        for (int i = 0; i < 5; ++i)
            p.v("float", i)
                .v("float", 1)
                .v("float", 2)
                .v("uchar", 1)
                .v("uchar", 2)
                .v("uchar", 3)
                .v("uchar", 1)
                .v("float", 9);
        p.v("uchar", 3).v("uint", 0).v("uint", 1).v("uint", 2).v("int", 7);
        p.v("uchar", 4).v("uint", 0).v("uint", 2).v("uint", 3).v("uint", 4).v("int", 7);
        const std::string full = p.bytes();
        Mesh m = parse(full);
        ASSERT_EQ(m.face_indices, kSquareIndices);
        for (size_t len = 0; len < full.size(); ++len) {
            std::string msg = error_of(full.substr(0, len), "cut.ply");
            EXPECT_EQ(msg.rfind("cut.ply: ", 0), 0u) << len << ": " << msg;
            if (len >= p.head.size() + 11) {
                EXPECT_TRUE(has(msg, "truncated (file ends)") || has(msg, "bytes after the header"))
                    << len << ": " << msg;
            }
        }
    }
}

TEST(PlyReader, TruncatedAsciiBodies) {
    Ply p(Fmt::ascii);
    p.h("element vertex 5").h(kXyz).h("element face 2").h("property list uchar int vertex_indices");
    for (int i = 0; i < 5; ++i) p.v("float", i).v("float", 1).v("float", 2).row();
    square_faces(p, "uchar", "int");
    const std::string full = p.bytes();
    const size_t body = full.size() - p.body.size();
    // Any cut that drops a whole value must fail; the parser must never crash on any cut.
    ASSERT_EQ(full.substr(full.size() - 3), "4 \n");
    for (size_t len = 0; len + 2 < full.size(); ++len) {
        std::unique_ptr<char[]> copy(new char[len + 1]);
        std::memcpy(copy.get(), full.data(), len);
        bool loaded = true;
        try {
            parse_ply(copy.get(), len, "cut.ply");
        } catch (const InputError&) {
            loaded = false;
        }
        // Every cut before the end of the last value "4" loses a value.
        EXPECT_FALSE(loaded) << len;
    }
    std::string msg = error_of(full.substr(0, body + 35 + 9 + 4));  // "4 0 " of face 1
    EXPECT_TRUE(has(msg, "bad.ply: line 16: face 1: the line ends before property")) << msg;
}

// MeshLab's texnumber over several TextureFile comments: one material per texture the faces
// use (in texture order, unused ones dropped), an index per face; one texture in use: none.
TEST(PlyReader, TexnumberGivesOneMaterialPerTextureTheFacesUse) {
    const std::string head =
        "ply\nformat ascii 1.0\ncomment TextureFile a.png\ncomment TextureFile unused.png\n"
        "comment TextureFile b c.png\nelement vertex 4\nproperty float x\nproperty float "
        "y\nproperty float z\nelement face 3\nproperty list uchar int vertex_indices\n"
        "property int texnumber\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    Mesh m = parse(head + "3 0 1 2 2\n3 0 2 3 0\n3 1 2 3 2\n");
    ASSERT_EQ(m.materials.size(), 2u);
    EXPECT_EQ(m.materials[0].name, "a.png");
    EXPECT_EQ(m.materials[0].texture, "a.png");
    EXPECT_EQ(m.materials[1].texture, "b c.png");
    EXPECT_TRUE(m.materials[1].base_color.empty());
    EXPECT_EQ(m.face_materials, (std::vector<uint32_t>{1, 0, 1}));
    EXPECT_EQ(m.texture, "b c.png");  // face 0's
    Mesh one = parse(head + "3 0 1 2 1\n3 0 2 3 1\n3 1 2 3 1\n");
    EXPECT_TRUE(one.materials.empty());
    EXPECT_TRUE(one.face_materials.empty());
    EXPECT_EQ(one.texture, "unused.png");
}

// Blender's layout (fixed-size vertex records, one list of uint indices per face) is read by
// the binary fast path; the same values written as ASCII go through the general reader. Both
// byte orders must give exactly what ASCII gives, and a cut anywhere in the body is still
// "truncated".
TEST(PlyReader, BinaryFastPathGivesWhatTheGeneralReaderGives) {
    const int n = 500, faces = 300;
    uint32_t seed = 12345;
    auto next = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return seed >> 8;
    };
    std::vector<double> values;  // per vertex: x y z nx ny nz (float), r g b a (uchar), s t
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < 6; ++k) values.push_back(float((int(next() % 20001) - 10000) * 1e-3));
        for (int k = 0; k < 4; ++k) values.push_back(next() % 256);
        for (int k = 0; k < 2; ++k) values.push_back(float((next() % 10001) * 1e-4));
    }
    std::vector<std::vector<uint32_t>> polygons;
    for (int f = 0; f < faces; ++f) {
        std::vector<uint32_t> poly(3 + next() % 4);
        for (uint32_t& v : poly) v = next() % n;
        polygons.push_back(poly);
    }
    auto write = [&](Fmt fmt, const char* index_type) {
        Ply p(fmt);
        p.h("element vertex " + std::to_string(n)).h(kXyz);
        p.h("property float nx").h("property float ny").h("property float nz");
        p.h("property uchar red").h("property uchar green").h("property uchar blue");
        p.h("property uchar alpha").h("property float s").h("property float t");
        p.h("element face " + std::to_string(faces));
        p.h(std::string("property list uchar ") + index_type + " vertex_indices");
        for (int i = 0; i < n; ++i) {
            for (int k = 0; k < 12; ++k)
                p.v(k >= 6 && k < 10 ? "uchar" : "float", values[12 * i + k]);
            p.row();
        }
        for (const auto& poly : polygons) {
            p.v("uchar", double(poly.size()));
            for (uint32_t v : poly) p.v(index_type, v);
            p.row();
        }
        return p;
    };
    const Mesh ascii = parse(write(Fmt::ascii, "uint").bytes());
    ASSERT_EQ(ascii.vertex_count(), size_t(n));
    ASSERT_EQ(ascii.face_offsets.size(), size_t(faces + 1));
    for (Fmt fmt : {Fmt::le, Fmt::be})
        for (const char* index_type : {"uint", "int"}) {
            const Ply p = write(fmt, index_type);
            const Mesh m = parse(p.bytes());
            EXPECT_EQ(m.positions, ascii.positions);
            EXPECT_EQ(m.colors, ascii.colors);
            EXPECT_EQ(m.uvs, ascii.uvs);
            EXPECT_EQ(m.face_offsets, ascii.face_offsets);
            EXPECT_EQ(m.face_indices, ascii.face_indices);
            const std::string full = p.bytes();
            // Cut in the vertex records, the header's size check refuses the file; cut in the
            // faces, the reader finds where it ends.
            for (size_t len = p.head.size() + 11; len < full.size(); len += 97) {
                std::string msg = error_of(full.substr(0, len));
                EXPECT_TRUE(has(msg, "truncated (file ends)") || has(msg, "the file has only"))
                    << len << ": " << msg;
            }
        }
}

}  // namespace
}  // namespace kb

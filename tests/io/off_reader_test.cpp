// Tests io/off_reader.cpp on OFF bytes generated here: the keyword variants, comments,
// counts glued to the keyword, colours, OFF BINARY in both byte orders, hostile input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/mesh_reader.h"

namespace kb {
namespace {

Mesh parse(const std::string& bytes, const std::string& name = "t.off") {
    return parse_off(bytes.data(), bytes.size(), name);
}

std::string error_of(const std::string& bytes, const std::string& name = "bad.off") {
    std::unique_ptr<char[]> copy(new char[bytes.size() + 1]);  // exact size for the sanitizers
    std::memcpy(copy.get(), bytes.data(), bytes.size());
    try {
        parse_off(copy.get(), bytes.size(), name);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "loaded without an error: " << bytes.substr(0, 200);
    return {};
}

bool has(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

// A unit square's 5 vertices (the centre last) and its two faces, a triangle and a quad.
const char* kVerts = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 0.25\n";
const std::vector<float> kPositions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 0.5f, 0.25f};
const std::vector<uint32_t> kOffsets = {0, 3, 7};
const std::vector<uint32_t> kIndices = {0, 1, 2, 0, 2, 3, 4};

void expect_square(const Mesh& m) {
    EXPECT_EQ(m.positions, kPositions);
    EXPECT_EQ(m.face_offsets, kOffsets);
    EXPECT_EQ(m.face_indices, kIndices);
}

TEST(OffReader, PlainOff) {
    Mesh m = parse(std::string("OFF\n5 2 0\n") + kVerts + "3 0 1 2\n4 0 2 3 4\n");
    expect_square(m);
    EXPECT_FALSE(m.has_colors());
}

TEST(OffReader, CountsOnTheKeywordLineGluedOrNot) {
    const std::string faces = "3 0 1 2\n4 0 2 3 4\n";
    expect_square(parse(std::string("OFF 5 2 0\n") + kVerts + faces));
    expect_square(parse(std::string("\t   OFF5 2 12 # ModelNet style\n") + kVerts + faces));
    expect_square(parse(std::string("OFF\n5 2\n") + kVerts + faces));  // no edge count
    expect_square(parse(std::string("OFF\r\n5 2 0\r\n") +
                        "0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n"
                        "0.5 0.5 0.25\r\n3 0 1 2\r\n4 0 2 3 4\r\n"));
}

TEST(OffReader, CommentsAnywhere) {
    const std::string s =
        "# leading comment\n\n  # indented\nOFF # after the keyword\n# between\n5 2 7 # counts\n\n"
        "0 0 0 # end of line\n# own line\n1 0 0\n\n1 1 0#glued\n0 1 0\n0.5 0.5 0.25\n"
        "# before faces\n3 0 1 2 # face comment\n4 0 2 3 4\n# the end\n# really";
    expect_square(parse(s));
}

TEST(OffReader, FaceColoursAreIgnored) {
    expect_square(parse(std::string("OFF\n5 2 0\n") + kVerts +
                        "3 0 1 2 1.0 0.0 0.0 0.75\n4 0 2 3 4  255 0 0\n"));
    expect_square(parse(std::string("OFF\n5 2 0\n") + kVerts + "3 0 1 2 7\n4 0 2 3 4\n"));
}

TEST(OffReader, CoffIntegerColours) {
    Mesh m = parse(
        "COFF\n5 2 0\n0 0 0 255 0 51\n1 0 0 255 0 51 102\n1 1 0 0 0 0 0\n0 1 0 1 1 1\n"
        "0.5 0.5 0.25 10 20 30 40\n3 0 1 2\n4 0 2 3 4\n");
    EXPECT_EQ(m.positions, kPositions);
    ASSERT_TRUE(m.has_colors());
    EXPECT_FLOAT_EQ(m.colors[0], 1.0f);
    EXPECT_FLOAT_EQ(m.colors[2], 0.2f);
    EXPECT_FLOAT_EQ(m.colors[3], 1.0f);  // three values: opaque
    EXPECT_FLOAT_EQ(m.colors[7], 0.4f);
    EXPECT_FLOAT_EQ(m.colors[12], 1.0f / 255.0f);  // this file's colours are 0..255
}

TEST(OffReader, CoffFloatColoursClamped) {
    Mesh m = parse(
        "COFF\n5 0 0\n0 0 0 0.5 0.25 1 0.75\n1 0 0 .05 .8 .1\n1 1 0 -0.5 0 0 1\n"
        "0 1 0 1 1 1 1\n0.5 0.5 0.25 0 0 0 0\n");
    ASSERT_TRUE(m.has_colors());
    EXPECT_EQ(m.colors[0], 0.5f);
    EXPECT_EQ(m.colors[3], 0.75f);
    EXPECT_EQ(m.colors[4], 0.05f);
    EXPECT_EQ(m.colors[7], 1.0f);
    EXPECT_EQ(m.colors[8], 0.0f);  // clamped
    EXPECT_EQ(m.face_count(), 0u);
}

TEST(OffReader, NormalsAreSkippedTextureCoordinatesKept) {
    const std::string faces = "3 0 1 2\n4 0 2 3 4\n";
    std::string noff = "NOFF\n5 2 0\n", cnoff = "CNOFF\n5 2 0\n", ncoff = "NCOFF\n5 2 0\n",
                stoff = "STOFF\n5 2 0\n", stcnoff = "STCNOFF\n5 2 0\n";
    for (size_t i = 0; i < 5; ++i) {
        std::string p = std::to_string(kPositions[3 * i]) + " " +
                        std::to_string(kPositions[3 * i + 1]) + " " +
                        std::to_string(kPositions[3 * i + 2]);
        noff += p + " 0 0 1\n";
        cnoff += p + " 0 0 1 1 0 0 1\n";
        ncoff += p + " 0 0 1 1 0 0\n";
        stoff += p + " 0.5 0.25\n";
        stcnoff += p + " 0 0 1 0 1 0 1 0.5 0.25\n";
    }
    expect_square(parse(noff + faces));
    for (const std::string& s : {cnoff, ncoff, stcnoff}) {
        Mesh m = parse(s + faces);
        expect_square(m);
        ASSERT_TRUE(m.has_colors());
        EXPECT_EQ(m.colors[3], 1.0f);
    }
    EXPECT_EQ(parse(cnoff + faces).colors[0], 1.0f);
    EXPECT_EQ(parse(stcnoff + faces).colors[1], 1.0f);
    Mesh st = parse(stoff + faces);
    expect_square(st);
    EXPECT_FALSE(st.has_colors());
    // STOFF / STCNOFF: s t are the vertex's last two values (Geomview's order).
    for (const std::string& s : {stoff, stcnoff}) {
        Mesh m = parse(s + faces);
        ASSERT_EQ(m.uvs.size(), 10u);
        EXPECT_EQ(m.uvs[0], 0.5f);
        EXPECT_EQ(m.uvs[9], 0.25f);
    }
    EXPECT_FALSE(parse(noff + faces).has_uvs());
    std::string nan_uv = "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 nan 0\n0 1 0 0 1\n3 0 1 2\n";
    EXPECT_NE(error_of(nan_uv).find("vertex 1"), std::string::npos) << error_of(nan_uv);
}

TEST(OffReader, KeepsPolygonsAndRepeatedIndices) {
    Mesh m = parse(
        "OFF\n8 3 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n4 0 0\n5 0 0\n6 0 0\n7 0 0\n"
        "8 7 6 5 4 3 2 1 0\n5 0 1 2 3 4\n3 1 1 2\n");
    EXPECT_EQ(m.face_offsets, (std::vector<uint32_t>{0, 8, 13, 16}));
    EXPECT_EQ(m.face_indices,
              (std::vector<uint32_t>{7, 6, 5, 4, 3, 2, 1, 0, 0, 1, 2, 3, 4, 1, 1, 2}));
}

// OFF BINARY payloads.
struct Bin {
    bool big_endian;
    std::string s;
    Bin& put(const void* p) {
        unsigned char b[4];
        std::memcpy(b, p, 4);
        if (big_endian) {
            std::swap(b[0], b[3]);
            std::swap(b[1], b[2]);
        }
        s.append(reinterpret_cast<const char*>(b), 4);
        return *this;
    }
    Bin& i(int32_t v) { return put(&v); }
    Bin& f(float v) { return put(&v); }
};

// Geomview's layout (colour count after each face) or OpenMesh's (none).
std::string binary_square(bool big_endian, bool color_counts, bool colors = false) {
    Bin b{big_endian, {}};
    b.i(5).i(2).i(0);
    for (size_t v = 0; v < 5; ++v) {
        b.f(kPositions[3 * v]).f(kPositions[3 * v + 1]).f(kPositions[3 * v + 2]);
        if (colors) b.f(0.25f * float(v)).f(2.0f).f(-1.0f).f(0.5f);
    }
    b.i(3).i(0).i(1).i(2);
    if (color_counts) b.i(0);
    b.i(4).i(0).i(2).i(3).i(4);
    if (color_counts) b.i(3).f(1).f(0).f(0);
    return std::string(colors ? "COFF BINARY\n" : "OFF BINARY\n") + b.s;
}

TEST(OffReader, BinaryBigEndianGeomview) {
    expect_square(parse(binary_square(true, true)));
}

TEST(OffReader, BinaryLittleEndianOpenMesh) {
    expect_square(parse(binary_square(false, false)));
}

TEST(OffReader, BinaryLittleEndianWithColourCounts) {
    expect_square(parse(binary_square(false, true)));
}

TEST(OffReader, BinaryColours) {
    Mesh m = parse(binary_square(true, true, true));
    expect_square(m);
    ASSERT_TRUE(m.has_colors());
    EXPECT_EQ(m.colors[4], 0.25f);
    EXPECT_EQ(m.colors[5], 1.0f);  // clamped
    EXPECT_EQ(m.colors[6], 0.0f);
    EXPECT_EQ(m.colors[7], 0.5f);
}

TEST(OffReader, RejectsFourAndNDimensionalVertices) {
    EXPECT_TRUE(
        has(error_of("4OFF\n1 0 0\n0 0 0 1\n"), "bad.off: line 1: \"4OFF\": 4-dimensional"));
    EXPECT_TRUE(has(error_of("\n\nnOFF\n5\n1 0 0\n0 0 0 0 1\n"),
                    "bad.off: line 3: \"nOFF\": n-dimensional"));
    EXPECT_TRUE(has(error_of("C4OFF\n1 0 0\n0 0 0 1\n"), "4-dimensional"));
}

TEST(OffReader, RejectsWhatIsNotOff) {
    EXPECT_TRUE(has(error_of(""), "bad.off: empty file"));
    EXPECT_TRUE(has(error_of("# only\n# comments\n"), "bad.off: no OFF keyword"));
    EXPECT_TRUE(has(error_of("ply\nformat ascii 1.0\n"), "bad.off: line 1: not an OFF file"));
    EXPECT_TRUE(has(error_of("appearance {\n}\nSTOFF\n0 0 0\n"), "found \"appearance\""));
    EXPECT_TRUE(has(error_of("CCOFF\n0 0 0\n"), "not an OFF file"));
    EXPECT_TRUE(has(error_of("off\n0 0 0\n"), "not an OFF file"));
}

TEST(OffReader, RejectsBadCounts) {
    EXPECT_TRUE(has(error_of("OFF\n"), "bad.off: line 2: the file ends before the vertex count"));
    EXPECT_TRUE(
        has(error_of("OFF\n(\n"), "bad.off: line 2: expected the vertex count, found \"(\""));
    EXPECT_TRUE(has(error_of("OFF\n3\n"), "face count"));
    EXPECT_TRUE(has(error_of("OFF\n-3 0 0\n"), "line 2: the vertex count -3 is out of range"));
    EXPECT_TRUE(has(error_of("OFF\n353535235358 6 0\n0 0 0\n"), "out of range"));
    EXPECT_TRUE(has(error_of("OFF\n3 1 x\n"), "line 2: expected the edge count, found \"x\""));
    EXPECT_TRUE(has(error_of("OFF\n3 1 0 9\n"), "line 2: unexpected \"9\" after the counts"));
    std::string msg = error_of("OFF\n4000000000 0 0\n");
    EXPECT_TRUE(has(msg, "bad.off: line 2: the header declares 4000000000 vertices")) << msg;
    msg = error_of("OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_TRUE(has(msg, "4000000000 faces, more than the rest of the file")) << msg;
}

TEST(OffReader, RejectsBadVertices) {
    struct Case {
        std::string text;
        std::string want;
    };
    const std::string pad(64, '\n');  // keeps the file above the size its counts promise
    const std::vector<Case> cases = {
        {"OFF\n2 0 0\n0 0 0\n0 abc 0\n",
         "line 4: vertex 1: expected a finite number, found \"abc\""},
        {"OFF\n2 0 0\n0 0 0\n1.0abc 0 0\n",
         "line 4: vertex 1: expected a finite number, found \"1.0abc\""},
        {"OFF\n1 0 0\nnan 0 0\n", "line 3: vertex 0: expected a finite number, found \"nan\""},
        {"OFF\n1 0 0\n0 -inf 0\n", "line 3: vertex 0: expected a finite number, found \"-inf\""},
        {"OFF\n1 0 0\n0 0 1e39\n", "line 3: vertex 0: coordinate"},
        {"OFF\n1 0 0\n0 0 1e400\n", "line 3: vertex 0: expected a finite number, found \"1e400\""},
        {"OFF\n1 0 0\n0 0\n", "line 3: vertex 0: expected 3 values, found 2"},
        {"OFF\n1 0 0\n0 0 0 1\n", "line 3: vertex 0: expected 3 values, found 4"},
        {"COFF\n1 0 0\n0 0 0 1\n", "line 3: vertex 0: expected 6 or 7 values, found 4"},
        {"COFF\n1 0 0\n0 0 0 1 nan 1\n", "line 3: vertex 0: colour is not a finite number"},
        {"NOFF\n1 0 0\n0 0 0 0 0\n", "line 3: vertex 0: expected 6 values, found 5"},
    };
    for (const Case& c : cases) {
        std::string msg = error_of(c.text + pad);
        EXPECT_TRUE(has(msg, "bad.off: " + c.want)) << c.text << "-> " << msg;
    }
}

TEST(OffReader, RejectsBadFaces) {
    struct Case {
        std::string faces;
        std::string want;
    };
    const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
    const std::string pad(64, '\n');
    const std::vector<Case> cases = {
        {"3 0 1 -1\n", "line 6: face 0: vertex index -1 out of range (3 vertices)"},
        {"3 0 1 3\n", "line 6: face 0: vertex index 3 out of range (3 vertices)"},
        {"2 0 1\n", "line 6: face 0: has 2 vertices, a face needs at least 3"},
        {"-1\n", "line 6: face 0: has -1 vertices"},
        {"4 0 1 2 0\n", "line 6: face 0: has 4 vertices, more than the 3 in the file"},
        {"4000000000\n", "line 6: face 0: has 4000000000 vertices, more than the 3"},
        {"3 0 1\n2\n", "line 6: face 0: the line ends after 2 of 3 vertex indices"},
        {"3 0 1 x\n", "line 6: face 0: expected a vertex index, found \"x\""},
        {"3.0 0 1 2\n", "line 6: face 0: expected a vertex count, found \"3.0\""},
        {"3 0 1 2 red\n", "line 6: face 0: unexpected \"red\" after the vertex indices"},
        {"3 0 1 2 1 1 1 1 1\n", "line 6: face 0: unexpected \"1\" after the vertex indices"},
        {"3 0 1 2\n3 0 1 2\n", "line 7: unexpected \"3\" after the last face"},
        {"3 0 1 2\ngarbage\n", "line 7: unexpected \"garbage\" after the last face"},
    };
    for (const Case& c : cases) {
        std::string msg = error_of(head + c.faces + pad);
        EXPECT_TRUE(has(msg, "bad.off: " + c.want)) << c.faces << "-> " << msg;
    }
}

TEST(OffReader, RejectsCountLies) {
    // Two faces promised, one there (long coordinates keep it above the size check).
    std::string msg = error_of(
        "OFF\n3 2 0\n0.000000 0.000000 0.000000\n1.000000 0.000000 0.000000\n"
        "0.000000 1.000000 0.000000\n3 0 1 2\n");
    EXPECT_TRUE(has(msg, "bad.off: line 7: face 1: truncated")) << msg;
    msg = error_of("OFF\n0 1 0\n4000000000\n");
    EXPECT_TRUE(has(msg, "bad.off: line ")) << msg;

    // Binary: V=0, F=-1 (hostile corpus O3), then a face count one too many.
    Bin lie{true, {}};
    lie.i(0).i(-1).i(0);
    msg = error_of("OFF BINARY\n" + lie.s);
    EXPECT_TRUE(has(msg, "bad.off: byte 11: OFF BINARY counts")) << msg;
    std::string three = binary_square(true, true);
    Bin counts{true, {}};
    counts.i(5).i(3).i(0);
    three.replace(11, 12, counts.s);
    msg = error_of(three);
    EXPECT_TRUE(has(msg,
                    "bad.off: byte 11: OFF BINARY counts (5 vertices, 3 faces read "
                    "big-endian) do not fit the file size"))
        << msg;
    // Counts that fit, a body that ends early: the last face's colour is cut off.
    std::string full = binary_square(true, true);
    msg = error_of(full.substr(0, full.size() - 4));
    EXPECT_TRUE(has(msg, "bad.off: byte " + std::to_string(full.size() - 12) +
                             ": face 1: truncated (file ends) (read as big-endian)"))
        << msg;
}

TEST(OffReader, RejectsBadBinaryValues) {
    std::string s = binary_square(true, true);
    Bin nan{true, {}};
    nan.f(NAN);
    s.replace(11 + 12 + 4, 4, nan.s);
    std::string msg = error_of(s);
    EXPECT_TRUE(has(msg, "bad.off: byte 27: vertex 0: value 1 is not a finite number")) << msg;

    s = binary_square(false, false);
    Bin bad{false, {}};
    bad.i(5);
    s.replace(11 + 12 + 60 + 8, 4, bad.s);  // face 0's second index
    msg = error_of(s);
    EXPECT_TRUE(has(msg, "bad.off: byte 91: face 0: vertex index 5 out of range")) << msg;
}

// A small binary OFF cut at every length must always be an InputError, never a crash.
TEST(OffReader, TruncatedAtEveryByteOffset) {
    for (bool big_endian : {true, false}) {
        const std::string full = binary_square(big_endian, big_endian, big_endian);
        ASSERT_NO_THROW(parse(full));
        for (size_t len = 0; len < full.size(); ++len) {
            std::string msg = error_of(full.substr(0, len), "cut.off");
            EXPECT_EQ(msg.rfind("cut.off: ", 0), 0u) << len << ": " << msg;
        }
    }
}

TEST(OffReader, TruncatedAsciiBodies) {
    const std::string full = std::string("OFF\n5 2 0\n") + kVerts + "3 0 1 2\n4 0 2 3 4";
    ASSERT_NO_THROW(parse(full));
    // Every cut loses a face or part of one.
    for (size_t len = 0; len < full.size(); ++len) {
        std::string msg = error_of(full.substr(0, len), "cut.off");
        EXPECT_EQ(msg.rfind("cut.off: ", 0), 0u) << len << ": " << msg;
    }
}

}  // namespace
}  // namespace kb

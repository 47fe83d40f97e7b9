// Hostile PLY files through the keybake binary (docs/reliability.md): the classes P1-P6 of the
// shared hostile corpus (files that break OpenMesh 9's readers; not part of this repository)
// reproduced by generated files, bad counts, list lengths, indices, numbers and
// truncations. The test itself: tests/cli/hostile_cli_test.cpp.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tests/cli/hostile_inputs.h"

namespace kb::hostile {
namespace {

std::vector<Refused> ply_cases() {
    const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
    std::vector<Refused> v;
    // The corpus classes P1-P6.
    v.push_back({"P1_property_before_element",
                 "p.ply",
                 "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
                 "",
                 {"header line 3", "property before any element"}});
    v.push_back({"P2_no_end_header",
                 "p.ply",
                 "ply\nformat ascii 1.0\n",
                 "",
                 {"no end_header line", "byte 21"}});
    v.push_back({"P3_huge_vertex_count",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 4000000000\nend_header\n",
                 "",
                 {"header line 3", "the vertex element has no \"x\" property"}});
    v.push_back({"P3_huge_vertex_count_with_xyz",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 4000000000\n" + xyz + "end_header\n",
                 "",
                 {"header line 3", "declares 4000000000 records", "only 0 bytes"}});
    v.push_back({"P3_vertex_count_over_uint32",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 40000000000\n" + xyz + "end_header\n",
                 "",
                 {"header line 3", "count 40000000000 is too large"}});
    v.push_back(
        {"P4_garbage_token_loop",
         "p.ply",
         "ply\nformat ascii 1.0\nelement vertex 40000000\nproperty float x\nend_header\nz\n",
         "",
         {"header line 3", "the vertex element has no \"y\" property"}});
    v.push_back({"P4_garbage_token_loop_with_xyz",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 40000000\n" + xyz + "end_header\nz\n",
                 "",
                 {"header line 3", "declares 40000000 records", "only 2 bytes"}});
    v.push_back({"P4_garbage_token_honest_count",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "end_header\nz 0 0\n",
                 "",
                 {"line 8", "vertex 0", "\"x\"", "expected a finite number, found \"z\""}});
    v.push_back(
        {"P5_bin_huge_face_list",
         "p.ply",
         std::string("ply\nformat binary_little_endian 1.0\nelement vertex 0\nelement face "
                     "1\nproperty list int int vertex_indices\nend_header\n\xff\xff\xff\x7f",
                     120),
         "",
         {"header line 4", "element \"face\" declares 1 records of at least 16 bytes"}});
    v.push_back(
        {"P5_bin_huge_face_list_room_for_3",
         "p.ply",
         std::string("ply\nformat binary_little_endian 1.0\nelement vertex 0\nelement face "
                     "1\nproperty list int int vertex_indices\nend_header\n\xff\xff\xff\x7f",
                     120) +
             std::string(12, '\0'),
         "",
         {"byte 116", "face 0", "has 2147483647 vertices, more than the 0 in the file"}});
    v.push_back({"P6_face_list_before_vertex_idx_elem",
                 "p.ply",
                 "ply\nformat ascii 1.0\nproperty list uchar int vertex_indices\nend_header\n",
                 "",
                 {"header line 3", "property before any element"}});

    // Counts: 0, 1, 2^31, 2^32, negative.
    v.push_back({"count_0_vertices_with_a_face",
                 "p.ply",
                 ascii_ply("", "3 0 1 2\n", "0", "1"),
                 "",
                 {"line 10", "face 0", "has 3 vertices, more than the 0 in the file"}});
    v.push_back({"count_1_vertex_of_4",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, kTetraFaceLines, "1"),
                 "",
                 {"line 11", "face 0", "a face needs at least 3"}});
    v.push_back({"count_1_face_of_4",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, kTetraFaceLines, "4", "1"),
                 "",
                 {"line 15", "unexpected \"3\" after the last element"}});
    v.push_back({"count_2_pow_31",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, kTetraFaceLines, "2147483648"),
                 "",
                 {"header line 3", "declares 2147483648 records"}});
    v.push_back({"count_2_pow_32",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, kTetraFaceLines, "4", "4294967296"),
                 "",
                 {"header line 7", "4294967296 is too large"}});
    v.push_back({"count_negative",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, kTetraFaceLines, "-4"),
                 "",
                 {"header line 3", "\"-4\" is not a whole number"}});
    {
        BinaryPly b;
        std::string s = b.bytes();
        std::string h = b.header(), h2 = h;
        h2.replace(h2.find("vertex 4"), 8, "vertex 2147483648");
        v.push_back({"binary_count_2_pow_31",
                     "p.ply",
                     h2 + s.substr(h.size()),
                     "",
                     {"header line 3", "declares 2147483648 records of at least 12 bytes"}});
    }

    // List lengths 0, 1, 2 and 10^9, ascii and binary.
    for (const char* n : {"0", "1", "2"})
        v.push_back({std::string("list_length_") + n,
                     "p.ply",
                     ascii_ply(kTetraVertexLines, padded(std::string(n) +
                                                         (n[0] == '0'   ? ""
                                                          : n[0] == '1' ? " 0"
                                                                        : " 0 1") +
                                                         "\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")),
                     "",
                     {"line 14", "face 0", std::string("has ") + n + " vertices",
                      "a face needs at least 3"}});
    v.push_back({"list_length_10_pow_9",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n1000000000 0 1 3\n3 0 3 2\n3 1 2 3\n"),
                 "",
                 {"line 15", "face 1", "1000000000 does not fit uchar"}});
    v.push_back({"list_length_10_pow_9_uint_count",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n1000000000 0 1 3\n3 0 3 2\n3 1 2 3\n", "4",
                           "4", "uint int"),
                 "",
                 {"line 15", "face 1", "has 1000000000 vertices, more than the 4 in the file"}});
    {
        BinaryPly b;
        b.count_type = "uint";
        b.faces[2] = std::vector<int64_t>(3, 0);
        std::string s = b.bytes();
        size_t at = b.face_offset(2);
        uint32_t n = 1000000000;
        std::memcpy(&s[at], &n, 4);
        v.push_back({"binary_list_length_10_pow_9",
                     "p.ply",
                     s,
                     "",
                     {"byte " + std::to_string(at), "face 2", "1000000000 vertices"}});
        b = BinaryPly();
        b.faces[1] = {0, 1};
        v.push_back({"binary_list_length_2",
                     "p.ply",
                     b.bytes() + std::string(4, '\0'),
                     "",
                     {"byte " + std::to_string(b.face_offset(1)), "face 1", "has 2 vertices"}});
    }

    // Indices out of range and negative.
    v.push_back({"index_out_of_range",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n3 0 3 4\n3 1 2 3\n"),
                 "",
                 {"line 16", "face 2", "vertex index 4 out of range (4 vertices)"}});
    v.push_back({"index_negative",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n3 0 -1 3\n3 0 3 2\n3 1 2 3\n"),
                 "",
                 {"line 15", "face 1", "negative vertex index -1"}});
    {
        BinaryPly b;
        b.faces[3] = {1, 2, 7};
        v.push_back({"binary_index_out_of_range",
                     "p.ply",
                     b.bytes(),
                     "",
                     {"byte " + std::to_string(b.face_offset(3) + 9), "face 3",
                      "vertex index 7 out of range"}});
        b = BinaryPly();
        b.index_type = "int";
        b.faces[0] = {0, -2, 1};
        v.push_back({"binary_index_negative",
                     "p.ply",
                     b.bytes(),
                     "",
                     {"byte " + std::to_string(b.face_offset(0) + 5), "face 0",
                      "negative vertex index -2"}});
    }

    // NaN, Inf, 1e39 and garbage tokens.
    for (const char* tok : {"nan", "NaN", "inf", "-inf", "1.0abc", "0x1p3", "--1", "1e", ""}) {
        std::string t = tok;
        std::string name = "ascii_token_";
        for (char ch : t) name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
        if (t.empty()) {
            // a missing value: the line ends early
            v.push_back({name + "missing",
                         "p.ply",
                         ascii_ply(padded("0 0 0\n1 0 0\n0 1\n0 0 1\n"), kTetraFaceLines),
                         "",
                         {"line 12", "vertex 2", "the line ends before property \"z\""}});
            continue;
        }
        v.push_back({name,
                     "p.ply",
                     ascii_ply("0 0 0\n1 0 0\n0 " + t + " 0\n0 0 1\n", kTetraFaceLines),
                     "",
                     {"line 12", "vertex 2", "\"y\"", "found \"" + t + "\""}});
    }
    v.push_back({"ascii_1e39",
                 "p.ply",
                 ascii_ply("0 0 0\n1e39 0 0\n0 1 0\n0 0 1\n", kTetraFaceLines),
                 "",
                 {"line 11", "vertex 1", "1e39 does not fit float"}});
    v.push_back({"ascii_1e400",
                 "p.ply",
                 ascii_ply("0 0 0\n1 0 0\n0 1 0\n0 0 1e400\n", kTetraFaceLines),
                 "",
                 {"line 13", "vertex 3", "found \"1e400\""}});
    v.push_back({"ascii_garbage_index",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n3 0 x 2\n3 1 2 3\n"),
                 "",
                 {"line 16", "face 2", "expected an integer, found \"x\""}});
    v.push_back({"ascii_fractional_index",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n3 0 1.5 3\n3 0 3 2\n3 1 2 3\n"),
                 "",
                 {"line 15", "face 1", "expected an integer, found \"1.5\""}});
    v.push_back({"ascii_extra_value",
                 "p.ply",
                 ascii_ply("0 0 0 7\n1 0 0\n0 1 0\n0 0 1\n", kTetraFaceLines),
                 "",
                 {"line 10", "vertex 0", "unexpected \"7\" after the last property"}});
    {
        for (double bad : {double(NAN), double(INFINITY), -double(INFINITY)}) {
            BinaryPly b;
            b.positions[2][1] = bad;
            std::string name = std::isnan(bad) ? "nan" : bad > 0 ? "inf" : "minus_inf";
            size_t at = b.header().size() + (2 * 3 + 1) * 4;
            v.push_back(
                {"binary_float_" + name,
                 "p.ply",
                 b.bytes(),
                 "",
                 {"byte " + std::to_string(at), "vertex 2", "\"y\" is not a finite number"}});
            b.coord = "double";
            at = b.header().size() + (2 * 3 + 1) * 8;
            v.push_back(
                {"binary_double_" + name,
                 "p.ply",
                 b.bytes(),
                 "",
                 {"byte " + std::to_string(at), "vertex 2", "\"y\" is not a finite number"}});
        }
        BinaryPly b;
        b.coord = "double";
        b.positions[3][2] = 1e39;
        v.push_back({"binary_double_1e39",
                     "p.ply",
                     b.bytes(),
                     "",
                     {"byte " + std::to_string(b.header().size() + (3 * 3 + 2) * 8), "vertex 3",
                      "does not fit float"}});
    }

    // Truncated ascii bodies: a vertex line, the faces.
    // Most truncations fail the first check, the counts against the file size; padded
    // lines get past it to the record that is missing.
    v.push_back({"ascii_truncated_in_vertices",
                 "p.ply",
                 ascii_ply("0 0 0\n1 0 0\n", ""),
                 "",
                 {"header line 3", "declares 4 records of at least 6 bytes", "only 12 bytes"}});
    v.push_back({"ascii_truncated_in_vertices_padded",
                 "p.ply",
                 ascii_ply(padded("0 0 0\n1 0 0\n"), ""),
                 "",
                 {"line 12", "vertex 2", "truncated", "declares 4 vertex records"}});
    v.push_back({"ascii_truncated_in_faces",
                 "p.ply",
                 ascii_ply(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n"),
                 "",
                 {"header line 7", "declares 4 records of at least 8 bytes", "only 40 bytes"}});
    v.push_back({"ascii_truncated_in_faces_padded",
                 "p.ply",
                 ascii_ply(padded(kTetraVertexLines), "3 0 2 1\n3 0 1 3\n"),
                 "",
                 {"line 16", "face 2", "truncated", "declares 4 face records"}});
    v.push_back({"ascii_truncated_in_a_face",
                 "p.ply",
                 ascii_ply(padded(kTetraVertexLines), "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2"),
                 "",
                 {"line 17", "face 3", "the line ends before property \"vertex_indices\""}});

    // Header problems beyond the corpus.
    v.push_back({"not_ply", "p.ply", "OFF\n4 4 0\n", "", {"not a PLY file", "\"OFF\""}});
    v.push_back({"empty_file", "p.ply", "", "", {"empty file"}});
    v.push_back({"unknown_format",
                 "p.ply",
                 "ply\nformat binary_middle_endian 1.0\nend_header\n",
                 "",
                 {"header line 2", "unknown format \"binary_middle_endian\""}});
    v.push_back({"no_z",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                 "end_header\n0 0\n",
                 "",
                 {"header line 3", "no \"z\" property"}});
    v.push_back({"float_face_indices",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                     "element face 1\nproperty list uchar float vertex_indices\nend_header\n"
                     "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                 "",
                 {"header line 7", "index type float, an integer type is needed"}});
    v.push_back({"unknown_type",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
                 "",
                 {"header line 4", "unknown property type \"float128\""}});
    {
        const char nul_line[] = "ply\nformat ascii 1.0\nelement vertex 0\n\0\0\0\nend_header\n";
        v.push_back({"nul_bytes_in_header",
                     "p.ply",
                     std::string(nul_line, sizeof nul_line - 1),
                     "",
                     {"header line 4", "unknown header line \"\\x00\\x00\\x00\""}});
    }
    // Appearance (docs/appearance.md): texture coordinates and MeshLab's per-corner lists.
    const std::string tri_faces = "element face 1\nproperty list uchar int vertex_indices\n";
    v.push_back({"uv_not_finite",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                     "property float s\nproperty float t\n" + tri_faces +
                     "end_header\n0 0 0 0 0\n1 0 0 nan 0\n0 1 0 0 1\n3 0 1 2\n",
                 "",
                 {"line 13", "vertex 1", "property \"s\""}});
    {
        std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz +
                          "property float u\nproperty float v\n" + tri_faces + "end_header\n";
        for (int i = 0; i < 3; ++i) {
            for (float c : {float(i & 1), float(i >> 1), 0.0f}) put_le(bin, c);
            put_le(bin, 0.5f);
            put_le(bin, i == 2 ? INFINITY : 0.5f);
        }
        bin += '\3';
        for (int32_t k : {0, 1, 2}) put_le(bin, k);
        v.push_back({"uv_infinite_binary", "p.ply", bin, "", {"vertex 2", "property \"v\""}});
    }
    const std::string corner_faces =
        "element face 1\nproperty list uchar int vertex_indices\n"
        "property list uchar float texcoord\n";
    v.push_back({"texcoord_list_wrong_length",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + corner_faces +
                     "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 4 0 0 1 0\n",
                 "",
                 {"face 0", "texcoord list of 4 values, expected 2 x 3 corners"}});
    v.push_back({"texcoord_list_huge_length",
                 "p.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                     "element face 1\nproperty list uchar int vertex_indices\n"
                     "property list int float texcoord\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                     "3 0 1 2 2000000000 0 0\n",
                 "",
                 {"face 0", "texcoord list of 2000000000 values"}});
    v.push_back({"texnumber_out_of_range",
                 "p.ply",
                 "ply\nformat ascii 1.0\ncomment TextureFile a.png\nelement vertex 3\n" + xyz +
                     corner_faces +
                     "property int texnumber\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                     "3 0 1 2 6 0 0 1 0 0 1 7\n",
                 "",
                 {"face 0", "texnumber 7 out of range (1 TextureFile comments)"}});
    return v;
}

INSTANTIATE_TEST_SUITE_P(Ply, RefusedInput, ::testing::ValuesIn(ply_cases()), param_name);

}  // namespace
}  // namespace kb::hostile

// Hostile OFF files through the keybake binary (docs/reliability.md): the classes O1-O6 of the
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

std::vector<Refused> off_cases() {
    std::vector<Refused> v;
    // The corpus classes O1-O6 (O5 is a correct load: see ValidButUnusual).
    v.push_back({"O1_no_counts",
                 "o.off",
                 "OFF\n",
                 "",
                 {"line 2", "the file ends before the vertex count"}});
    v.push_back({"O1b_bad_counts",
                 "o.off",
                 "OFF\n(\n",
                 "",
                 {"line 2", "expected the vertex count, found \"(\""}});
    v.push_back({"O2_face_count_lie",
                 "o.off",
                 "OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                 "",
                 {"line 2", "declares 3 vertices and 4000000000 faces", "more than the rest"}});
    v.push_back({"O3_bin_face_count_lie",
                 "o.off",
                 std::string("OFF BINARY\n\0\0\0\0\xff\xff\xff\xff\0\0\0\0", 23),
                 "",
                 {"byte 11", "do not fit the file size"}});
    v.push_back({"O4_huge_vertex_count",
                 "o.off",
                 "OFF\n4000000000 0 0\n",
                 "",
                 {"line 2", "declares 4000000000 vertices"}});
    v.push_back({"O6_face_vertex_count_lie",
                 "o.off",
                 "OFF\n0 1 0\n4000000000\n",
                 "",
                 {"line 3", "face 0", "has 4000000000 vertices, more than the 0 in the file"}});

    // Counts: 0, 1, 2^31, 2^32, negative.
    v.push_back({"count_0_vertices_with_a_face",
                 "o.off",
                 ascii_off("", "3 0 1 2\n", "0 1 0"),
                 "",
                 {"line 3", "face 0", "has 3 vertices, more than the 0 in the file"}});
    v.push_back({"count_1_vertex_of_4",
                 "o.off",
                 ascii_off(kTetraVertexLines, kTetraFaceLines, "1 4 0"),
                 "",
                 {"line 4", "face 0", "has 1 vertices, a face needs at least 3"}});
    v.push_back({"count_1_face_of_4",
                 "o.off",
                 ascii_off(kTetraVertexLines, kTetraFaceLines, "4 1 0"),
                 "",
                 {"line 8", "unexpected \"3\" after the last face"}});
    v.push_back({"count_2_pow_31",
                 "o.off",
                 ascii_off(kTetraVertexLines, kTetraFaceLines, "2147483648 4 0"),
                 "",
                 {"line 2", "declares 2147483648 vertices"}});
    v.push_back({"count_2_pow_32",
                 "o.off",
                 ascii_off(kTetraVertexLines, kTetraFaceLines, "4 4294967296 0"),
                 "",
                 {"line 2", "the face count 4294967296 is out of range"}});
    v.push_back({"count_negative",
                 "o.off",
                 ascii_off(kTetraVertexLines, kTetraFaceLines, "-4 4 0"),
                 "",
                 {"line 2", "the vertex count -4 is out of range"}});
    v.push_back({"binary_count_negative",
                 "o.off",
                 binary_off(kTetraCoords, kTetraFaces, -4),
                 "",
                 {"byte 11", "do not fit the file size"}});
    v.push_back({"binary_count_2_pow_31",
                 "o.off",
                 binary_off(kTetraCoords, kTetraFaces, 4, int64_t(1) << 31),
                 "",
                 {"byte 11", "do not fit the file size"}});

    // List lengths 0, 1, 2, 10^9.
    for (const char* n : {"0", "1", "2"})
        v.push_back({std::string("list_length_") + n,
                     "o.off",
                     ascii_off(padded(kTetraVertexLines), "3 0 2 1\n" + std::string(n) +
                                                              (n[0] == '0'   ? ""
                                                               : n[0] == '1' ? " 0"
                                                                             : " 0 1") +
                                                              "\n3 0 3 2\n3 1 2 3\n"),
                     "",
                     {"line 8", "face 1", std::string("has ") + n + " vertices"}});
    v.push_back({"list_length_10_pow_9",
                 "o.off",
                 ascii_off(kTetraVertexLines, "1000000000 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
                 "",
                 {"line 7", "face 0", "has 1000000000 vertices, more than the 4 in the file"}});
    v.push_back({"binary_list_length_10_pow_9",
                 "o.off",
                 binary_off(kTetraCoords, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
                     .replace(23 + 48 + 16, 4, std::string("\x00\xca\x9a\x3b", 4)),
                 "",
                 {"face 1", "has 1000000000 vertices"}});
    v.push_back({"face_vertex_count_lie_short",
                 "o.off",
                 ascii_off(kTetraVertexLines, "3 0 2 1\n4 0 1 3\n3 0 3 2\n3 1 2 3\n"),
                 "",
                 {"line 8", "face 1", "the line ends after 3 of 4 vertex indices"}});

    // Indices out of range and negative.
    v.push_back({"index_out_of_range",
                 "o.off",
                 ascii_off(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 4\n"),
                 "",
                 {"line 10", "face 3", "vertex index 4 out of range (4 vertices)"}});
    v.push_back({"index_negative",
                 "o.off",
                 ascii_off(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n3 0 -3 2\n3 1 2 3\n"),
                 "",
                 {"line 9", "face 2", "vertex index -3 out of range"}});
    v.push_back({"binary_index_out_of_range",
                 "o.off",
                 binary_off(kTetraCoords, {{0, 2, 1}, {0, 1, 3}, {0, 3, 9}, {1, 2, 3}}),
                 "",
                 {"face 2", "vertex index 9 out of range (4 vertices)"}});
    v.push_back({"binary_index_negative",
                 "o.off",
                 binary_off(kTetraCoords, {{0, 2, 1}, {0, -1, 3}, {0, 3, 2}, {1, 2, 3}}),
                 "",
                 {"face 1", "vertex index -1 out of range"}});

    // NaN, Inf, 1e39 and garbage tokens.
    for (const char* tok : {"nan", "inf", "-inf", "1.0abc", "0x10", "1,5"}) {
        std::string t = tok, name = "ascii_token_";
        for (char ch : t) name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
        v.push_back({name,
                     "o.off",
                     ascii_off("0 0 0\n1 0 0\n0 " + t + " 0\n0 0 1\n", kTetraFaceLines),
                     "",
                     {"line 5", "vertex 2", "found \"" + t + "\""}});
    }
    v.push_back({"ascii_1e39",
                 "o.off",
                 ascii_off("0 0 0\n1 0 1e39\n0 1 0\n0 0 1\n", kTetraFaceLines),
                 "",
                 {"line 4", "vertex 1", "does not fit float"}});
    v.push_back({"ascii_garbage_index",
                 "o.off",
                 ascii_off(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 two 3\n"),
                 "",
                 {"line 10", "face 3", "expected a vertex index, found \"two\""}});
    v.push_back({"ascii_missing_coordinate",
                 "o.off",
                 ascii_off("0 0 0\n1 0\n0 1 0\n0 0 1\n", kTetraFaceLines),
                 "",
                 {"line 4", "vertex 1", "expected 3 values, found 2"}});
    v.push_back({"noff_missing_normals",
                 "o.off",
                 "NOFF\n4 4 0\n" + padded(kTetraVertexLines) + kTetraFaceLines,
                 "",
                 {"line 3", "vertex 0", "expected 6 values, found 3"}});
    for (float bad : {NAN, INFINITY}) {
        std::vector<float> c = kTetraCoords;
        c[7] = bad;
        v.push_back({std::string("binary_") + (std::isnan(bad) ? "nan" : "inf"),
                     "o.off",
                     binary_off(c, kTetraFaces),
                     "",
                     {"byte " + std::to_string(23 + 7 * 4), "vertex 2", "not a finite number"}});
    }
    v.push_back({"ascii_truncated_in_vertices",
                 "o.off",
                 ascii_off("0 0 0\n1 0 0\n", ""),
                 "",
                 {"line 2", "declares 4 vertices and 4 faces", "(13 bytes) can hold"}});
    v.push_back({"ascii_truncated_in_vertices_padded",
                 "o.off",
                 ascii_off(padded("0 0 0\n1 0 0\n"), ""),
                 "",
                 {"line 5", "vertex 2", "truncated", "declares 4 vertices"}});
    v.push_back({"ascii_truncated_in_faces",
                 "o.off",
                 ascii_off(kTetraVertexLines, "3 0 2 1\n3 0 1 3\n"),
                 "",
                 {"line 2", "more than the rest of the file (41 bytes) can hold"}});
    v.push_back({"ascii_truncated_in_faces_padded",
                 "o.off",
                 ascii_off(padded(kTetraVertexLines), "3 0 2 1\n3 0 1 3\n"),
                 "",
                 {"line 9", "face 2", "truncated", "declares 4 faces"}});
    v.push_back({"not_off",
                 "o.off",
                 "ply\nformat ascii 1.0\n",
                 "",
                 {"line 1", "not an OFF file", "\"ply\""}});
    v.push_back(
        {"four_dimensional", "o.off", "4OFF\n1 0 0\n0 0 0 1\n", "", {"line 1", "4-dimensional"}});
    return v;
}

INSTANTIATE_TEST_SUITE_P(Off, RefusedInput, ::testing::ValuesIn(off_cases()), param_name);

}  // namespace
}  // namespace kb::hostile

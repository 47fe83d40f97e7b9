// Tests io/mesh_reader.cpp: dispatch by extension, file errors, OBJ/STL through OpenMesh, and
// OpenMesh as an oracle for our own PLY and OFF readers on files it reads correctly.
#include "io/mesh_reader.h"

#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

using OMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

std::string error_of(const std::string& path) {
    try {
        read_mesh(path);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << path << " loaded without an error";
    return {};
}

bool has(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

// A closed, manifold cube of 6 quads (outward, counter-clockwise), slightly irregular so
// that every coordinate differs.
Mesh cube() {
    Mesh m;
    for (int i = 0; i < 8; ++i) {
        m.positions.push_back(float(i & 1) + 0.125f * float(i));
        m.positions.push_back(float((i >> 1) & 1) - 0.0625f * float(i));
        m.positions.push_back(float((i >> 2) & 1) + 0.5f);
    }
    const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    m.face_offsets = {0};
    for (const auto& q : quads) {
        m.face_indices.insert(m.face_indices.end(), q, q + 4);
        m.face_offsets.push_back(uint32_t(m.face_indices.size()));
    }
    return m;
}

// A closed, manifold octahedron of 8 triangles.
Mesh octahedron() {
    Mesh m;
    m.positions = {1, 0, 0, -1, 0, 0, 0, 1.5f, 0, 0, -1.5f, 0, 0, 0, 2, 0, 0, -2};
    const uint32_t tris[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    m.face_offsets = {0};
    for (const auto& t : tris) {
        m.face_indices.insert(m.face_indices.end(), t, t + 3);
        m.face_offsets.push_back(uint32_t(m.face_indices.size()));
    }
    return m;
}

std::string ascii_ply(const Mesh& m) {
    std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.vertex_count()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(m.face_count()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
    char buf[64];
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", m.positions[3 * v],
                      m.positions[3 * v + 1], m.positions[3 * v + 2]);
        s += buf;
    }
    for (size_t f = 0; f < m.face_count(); ++f) {
        s += std::to_string(m.face_offsets[f + 1] - m.face_offsets[f]);
        for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k)
            s.append(" ").append(std::to_string(m.face_indices[k]));
        s += "\n";
    }
    return s;
}

std::string ascii_off(const Mesh& m) {
    std::string s =
        "OFF\n" + std::to_string(m.vertex_count()) + " " + std::to_string(m.face_count()) + " 0\n";
    std::string ply = ascii_ply(m);
    return s + ply.substr(ply.find("end_header\n") + 11);  // the same body
}

Mesh from_openmesh(const OMesh& om) {
    Mesh m;
    for (auto vh : om.vertices())
        for (int k = 0; k < 3; ++k) m.positions.push_back(om.point(vh)[k]);
    m.face_offsets = {0};
    for (auto fh : om.faces()) {
        for (auto vh : om.fv_range(fh)) m.face_indices.push_back(uint32_t(vh.idx()));
        m.face_offsets.push_back(uint32_t(m.face_indices.size()));
    }
    return m;
}

void expect_same(const Mesh& a, const Mesh& b) {
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.face_offsets, b.face_offsets);
    EXPECT_EQ(a.face_indices, b.face_indices);
}

TEST(MeshReader, DispatchesByExtensionIgnoringCase) {
    const std::string dir = test::scratch_dir("mesh_reader_dispatch");
    const Mesh m = cube();
    test::write_file(dir + "/a.PLY", ascii_ply(m));
    test::write_file(dir + "/b.Off", ascii_off(m));
    test::write_test_ply(dir + "/c.ply", m);
    expect_same(read_mesh(dir + "/a.PLY"), m);
    expect_same(read_mesh(dir + "/b.Off"), m);
    expect_same(read_mesh(dir + "/c.ply"), m);
}

TEST(MeshReader, FileErrorsNameThePath) {
    const std::string dir = test::scratch_dir("mesh_reader_errors");
    std::string msg = error_of(dir + "/missing.ply");
    EXPECT_TRUE(has(msg, dir + "/missing.ply: cannot open")) << msg;
    std::filesystem::create_directories(dir + "/folder.off");
    msg = error_of(dir + "/folder.off");
    EXPECT_TRUE(has(msg, dir + "/folder.off: is a directory")) << msg;
    test::write_file(dir + "/pose.xyz", "1 2 3\n");
    msg = error_of(dir + "/pose.xyz");
    EXPECT_TRUE(has(msg, dir + "/pose.xyz: unknown mesh file type \".xyz\"")) << msg;
    test::write_file(dir + "/pose", "1 2 3\n");
    EXPECT_TRUE(has(error_of(dir + "/pose"), "(no extension)"));
    msg = error_of(dir + "/missing.obj");
    EXPECT_TRUE(has(msg, dir + "/missing.obj: no such file")) << msg;
}

TEST(MeshReader, ParserErrorsStartWithThePath) {
    const std::string dir = test::scratch_dir("mesh_reader_parse_errors");
    test::write_file(dir + "/bad.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n");
    test::write_file(dir + "/bad.off", "OFF\n1 0 0\n0 0 nan\n");
    test::write_file(dir + "/empty.ply", "");
    EXPECT_EQ(error_of(dir + "/bad.ply").rfind(dir + "/bad.ply: header line 3: ", 0), 0u);
    EXPECT_EQ(error_of(dir + "/bad.off").rfind(dir + "/bad.off: line 3: vertex 0: ", 0), 0u);
    EXPECT_EQ(error_of(dir + "/empty.ply").rfind(dir + "/empty.ply: empty file", 0), 0u);
}

TEST(MeshReader, ReadsObjThroughOpenMesh) {
    const std::string dir = test::scratch_dir("mesh_reader_obj");
    const Mesh m = cube();
    std::string obj = "# cube\n";
    char buf[96];
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", m.positions[3 * v],
                      m.positions[3 * v + 1], m.positions[3 * v + 2]);
        obj += buf;
    }
    for (size_t f = 0; f < m.face_count(); ++f) {
        obj += "f";
        for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k)
            obj.append(" ").append(std::to_string(m.face_indices[k] + 1));
        obj += "\n";
    }
    test::write_file(dir + "/cube.OBJ", obj);
    expect_same(read_mesh(dir + "/cube.OBJ"), m);
}

TEST(MeshReader, ObjThatOpenMeshWouldAlterIsAnInputError) {
    // Two triangles wound the same way along edge 1-2: OpenMesh clones their vertices.
    const std::string dir = test::scratch_dir("mesh_reader_obj_bad");
    test::write_file(dir + "/bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 4 2 3\n");
    try {
        read_mesh(dir + "/bad.obj");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(dir + "/bad.obj: the file has 4 vertices and 2 faces"),
                  std::string::npos)
            << e.what();
    }
}

TEST(MeshReader, ReadsStlThroughOpenMesh) {
    const std::string dir = test::scratch_dir("mesh_reader_stl");
    const Mesh m = octahedron();
    std::string stl = "solid octa\n";
    for (size_t f = 0; f < m.face_count(); ++f) {
        stl += " facet normal 0 0 0\n  outer loop\n";
        for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) {
            const float* p = &m.positions[3 * m.face_indices[k]];
            stl += "   vertex " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
                   std::to_string(p[2]) + "\n";
        }
        stl += "  endloop\n endfacet\n";
    }
    stl += "endsolid octa\n";
    test::write_file(dir + "/octa.stl", stl);
    Mesh r = read_mesh(dir + "/octa.stl");
    EXPECT_EQ(r.face_count(), 8u);
    EXPECT_EQ(r.vertex_count(), 6u);  // OpenMesh merges STL's repeated corners
    EXPECT_EQ(r.face_indices.size(), 24u);
}

// OpenMesh reads these plain, manifold files correctly: it must agree with our readers.
TEST(MeshReader, AgreesWithOpenMeshOnFilesItReadsCorrectly) {
    const std::string dir = test::scratch_dir("mesh_reader_oracle");
    int n = 0;
    for (const Mesh& m : {cube(), octahedron()}) {
        const std::string stem = dir + "/m" + std::to_string(n++);
        test::write_file(stem + "_ascii.ply", ascii_ply(m));
        test::write_test_ply(stem + "_binary.ply", m);  // float xyz, list uchar int
        test::write_file(stem + ".off", ascii_off(m));
        for (const std::string& path : {stem + "_ascii.ply", stem + "_binary.ply", stem + ".off"}) {
            SCOPED_TRACE(path);
            OMesh om;
            OpenMesh::IO::Options opt;
            ASSERT_TRUE(OpenMesh::IO::read_mesh(om, path, opt));
            const Mesh ours = read_mesh(path);
            expect_same(ours, from_openmesh(om));
            expect_same(ours, m);
        }
    }
}

// And the other way round: what OpenMesh writes, we read back as OpenMesh holds it.
TEST(MeshReader, ReadsWhatOpenMeshWrites) {
    const std::string dir = test::scratch_dir("mesh_reader_openmesh_written");
    for (const Mesh& m : {cube(), octahedron()}) {
        OMesh om;
        for (size_t v = 0; v < m.vertex_count(); ++v)
            om.add_vertex(
                OMesh::Point(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]));
        for (size_t f = 0; f < m.face_count(); ++f) {
            std::vector<OMesh::VertexHandle> vh;
            for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k)
                vh.push_back(OMesh::VertexHandle(int(m.face_indices[k])));
            om.add_face(vh);
        }
        for (const char* name : {"/w.ply", "/wb.ply", "/w.off", "/wb.off"}) {
            SCOPED_TRACE(name);
            const std::string path = dir + name;
            OpenMesh::IO::Options opt;
            if (std::strchr(name, 'b')) opt += OpenMesh::IO::Options::Binary;
            ASSERT_TRUE(OpenMesh::IO::write_mesh(om, path, opt));
            expect_same(read_mesh(path), m);
        }
    }
}

}  // namespace
}  // namespace kb

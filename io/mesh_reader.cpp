// read_mesh: loads a pose file into memory and hands it to the reader its extension names.
#include "io/mesh_reader.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>

#include "core/error.h"

namespace kb {
namespace {

struct FileBytes {
    std::unique_ptr<char[]> data;
    size_t size = 0;
};

FileBytes load_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path + ": cannot open: " + std::strerror(errno));
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, std::fclose);
    FileBytes b;
    // One byte more than the size, so the end is seen without growing; files whose size is
    // unknown or changes (pipes) still read to the end.
    uintmax_t expected = std::filesystem::file_size(path, ec);
    size_t capacity = (ec ? 0 : size_t(expected)) + 1;
    b.data.reset(new char[capacity]);
    for (;;) {
        if (b.size == capacity) {
            std::unique_ptr<char[]> next(new char[2 * capacity]);
            std::memcpy(next.get(), b.data.get(), b.size);
            b.data = std::move(next);
            capacity *= 2;
        }
        size_t got = std::fread(b.data.get() + b.size, 1, capacity - b.size, f);
        if (got == 0) break;
        b.size += got;
    }
    if (std::ferror(f)) throw InputError(path + ": read error: " + std::strerror(errno));
    return b;
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext)
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    return ext;
}

// The numbers of "v" and "f" records of an OBJ file: what OpenMesh must give back.
struct ObjCounts {
    size_t vertices = 0, faces = 0;
};
ObjCounts count_obj_records(const FileBytes& b) {
    ObjCounts c;
    const char* p = b.data.get();
    const char* end = p + b.size;
    while (p < end) {
        while (p < end && (*p == ' ' || *p == '\t')) ++p;
        if (end - p >= 2 && (p[1] == ' ' || p[1] == '\t')) {
            if (p[0] == 'v') ++c.vertices;
            if (p[0] == 'f') ++c.faces;
        }
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
        p = nl ? nl + 1 : end;
    }
    return c;
}

// OBJ, STL and OM through OpenMesh, with the checks our own readers make.
Mesh read_with_openmesh(const std::string& path) {
    using OMesh = OpenMesh::PolyMesh_ArrayKernelT<>;
    OMesh om;
    bool ok = false;
    // OpenMesh's readers are singletons with per-read state in their members, and poses are
    // read on several threads: one OpenMesh read at a time.
    static std::mutex openmesh_mutex;
    std::lock_guard<std::mutex> lock(openmesh_mutex);
    try {
        OpenMesh::IO::Options opt;
        ok = OpenMesh::IO::read_mesh(om, path, opt);
    } catch (const std::exception& e) {
        throw InputError(path + ": OpenMesh could not read the file: " + e.what());
    } catch (...) {
        throw InputError(path + ": OpenMesh could not read the file");
    }
    if (!ok) throw InputError(path + ": OpenMesh could not read the file");

    Mesh m;
    const size_t vcount = om.n_vertices();
    m.positions.resize(3 * vcount);
    for (size_t v = 0; v < vcount; ++v) {
        const auto& p = om.point(OMesh::VertexHandle(int(v)));
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(p[k]))
                throw InputError(path + ": vertex " + std::to_string(v) +
                                 ": coordinate is not a finite number");
            m.positions[3 * v + k] = float(p[k]);
        }
    }
    const size_t fcount = om.n_faces();
    if (fcount > 0) {
        m.face_offsets.reserve(fcount + 1);
        m.face_offsets.push_back(0);
        m.face_indices.reserve(om.n_halfedges());
    }
    for (size_t f = 0; f < fcount; ++f) {
        size_t n = 0;
        // Starts at the face's first vertex as given to add_face.
        for (auto vh : om.fv_range(OMesh::FaceHandle(int(f)))) {
            if (vh.idx() < 0 || size_t(vh.idx()) >= vcount)
                throw InputError(path + ": face " + std::to_string(f) + ": vertex index " +
                                 std::to_string(vh.idx()) + " out of range");
            m.face_indices.push_back(uint32_t(vh.idx()));
            ++n;
        }
        if (n < 3)
            throw InputError(path + ": face " + std::to_string(f) + ": has " + std::to_string(n) +
                             " vertices, a face needs at least 3");
        m.face_offsets.push_back(uint32_t(m.face_indices.size()));
    }
    return m;
}

}  // namespace

Mesh read_mesh(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".ply" || ext == ".off") {
        FileBytes b = load_file(path);
        return ext == ".ply" ? parse_ply(b.data.get(), b.size, path)
                             : parse_off(b.data.get(), b.size, path);
    }
    if (ext == ".obj" || ext == ".stl" || ext == ".om") {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec))
            throw InputError(
                path + ": " +
                (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
        Mesh m = read_with_openmesh(path);
        if (ext == ".obj") {
            // OpenMesh silently appends cloned vertices for faces at non-manifold edges and
            // drops faces it cannot add: either would alter the pose, so it is an error.
            ObjCounts c = count_obj_records(load_file(path));
            if (c.vertices != m.vertex_count() || c.faces != m.face_count())
                throw InputError(path + ": the file has " + std::to_string(c.vertices) +
                                 " vertices and " + std::to_string(c.faces) +
                                 " faces, but OpenMesh's OBJ reader made " +
                                 std::to_string(m.vertex_count()) + " and " +
                                 std::to_string(m.face_count()) +
                                 " of them (non-manifold, duplicate or invalid faces); "
                                 "export as PLY or OFF instead");
        }
        return m;
    }
    throw InputError(path + ": unknown mesh file type " +
                     (ext.empty() ? std::string("(no extension)") : "\"" + ext + "\"") +
                     " (keybake reads .ply, .off, .obj, .stl, .om)");
}

}  // namespace kb

// read_mesh: loads a pose file into memory and hands it to the reader its extension names.
#include "io/mesh_reader.h"

#include <sys/mman.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "core/error.h"
#include "io/paths.h"

namespace kb {
namespace {

#if defined(__SANITIZE_ADDRESS__)
#define KB_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KB_ASAN 1
#endif
#endif

// A whole file in memory. Buffers of 2 MiB and more are anonymous memory mapped for them and
// marked for 2 MiB pages (MADV_HUGEPAGE; Linux's default THP mode is "madvise"): a 9 MB pose
// otherwise takes ~2200 page faults to read, and on virtual machines those cost more than
// parsing it (`keybake info` of 11 poses of 200k vertices: 0.92 s before, 0.41 s after, on
// the 2-core development VM). Best effort: without THP, 4 KiB pages as before. ASan builds
// keep heap buffers, whose redzones catch a parser reading past the end.
class FileBytes {
public:
    explicit FileBytes(size_t capacity) : capacity_(capacity) {
#ifndef KB_ASAN
        constexpr size_t kHuge = size_t(2) << 20;
        if (capacity >= kHuge) {
            map_bytes_ = (capacity + 2 * kHuge - 1) / kHuge * kHuge;  // room to align
            map_ = mmap(nullptr, map_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                        -1, 0);
            if (map_ == MAP_FAILED) throw std::bad_alloc();
            data_ = reinterpret_cast<char*>((uintptr_t(map_) + kHuge - 1) & ~(kHuge - 1));
            madvise(data_, (capacity + kHuge - 1) / kHuge * kHuge, MADV_HUGEPAGE);
            return;
        }
#endif
        heap_.reset(new char[capacity]);
        data_ = heap_.get();
    }
    ~FileBytes() {
        if (map_) munmap(map_, map_bytes_);
    }
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    FileBytes(FileBytes&& o) noexcept {
        swap(o);
    }
    FileBytes& operator=(FileBytes&& o) noexcept {
        swap(o);
        return *this;
    }

    char* data() const {
        return data_;
    }
    size_t capacity() const {
        return capacity_;
    }
    size_t size = 0;  // bytes read

private:
    void swap(FileBytes& o) noexcept {
        std::swap(heap_, o.heap_);
        std::swap(map_, o.map_);
        std::swap(map_bytes_, o.map_bytes_);
        std::swap(data_, o.data_);
        std::swap(capacity_, o.capacity_);
        std::swap(size, o.size);
    }
    std::unique_ptr<char[]> heap_;
    void* map_ = nullptr;
    size_t map_bytes_ = 0;
    char* data_ = nullptr;
    size_t capacity_ = 0;
};

FileBytes load_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path + ": cannot open: " + std::strerror(errno));
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, std::fclose);
    // One byte more than the size, so the end is seen without growing; files whose size is
    // unknown or changes (pipes) still read to the end.
    uintmax_t expected = std::filesystem::file_size(path, ec);
    FileBytes b((ec ? 0 : size_t(expected)) + 1);
    for (;;) {
        if (b.size == b.capacity()) {
            FileBytes next(2 * b.capacity());
            std::memcpy(next.data(), b.data(), b.size);
            next.size = b.size;
            b = std::move(next);
        }
        size_t got = std::fread(b.data() + b.size, 1, b.capacity() - b.size, f);
        if (got == 0) break;
        b.size += got;
    }
    if (std::ferror(f)) throw InputError(path + ": read error: " + std::strerror(errno));
    return b;
}

// The numbers of "v" and "f" records of an OBJ file: what OpenMesh must give back.
struct ObjCounts {
    size_t vertices = 0, faces = 0;
};
ObjCounts count_obj_records(const FileBytes& b) {
    ObjCounts c;
    const char* p = b.data();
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

// One line of a text file at a time, without its line end and surrounding blanks.
struct Lines {
    const char* p;
    const char* end;
    size_t number = 0;
    bool next(std::string_view& line) {
        if (p >= end) return false;
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
        const char* e = nl ? nl : end;
        line = std::string_view(p, size_t(e - p));
        p = nl ? nl + 1 : end;
        ++number;
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
            line.remove_suffix(1);
        while (!line.empty() && (line.front() == ' ' || line.front() == '\t'))
            line.remove_prefix(1);
        return true;
    }
};

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> w;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        size_t b = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > b) w.push_back(line.substr(b, i - b));
    }
    return w;
}

bool number_of(std::string_view text, double& v) {
    std::string s(text);
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end && *end == 0 && !s.empty() && std::isfinite(v);
}

// The materials `names` of an MTL file: Kd, d / Tr and map_Kd (relative to the MTL), one
// Material each, in the order of `names`. A missing MTL or material is a warning (printed) and
// that material without colour or texture; a map_Kd with options (-s, -o, -bm, ...) is an
// InputError: keybake does not transform UVs.
std::vector<Material> read_mtl(const std::string& path, const std::vector<std::string>& names,
                               std::vector<std::string>& warnings) {
    std::vector<Material> out;
    for (const std::string& n : names) out.push_back({n, {}, {}});
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        warnings.push_back(path + ": the material library cannot be read: no material");
        return out;
    }
    FileBytes b = load_file(path);
    Lines lines{b.data(), b.data() + b.size};
    std::string_view line;
    Material* in = nullptr;
    std::vector<bool> found(names.size(), false);
    std::vector<std::array<float, 4>> kd(names.size(), {1, 1, 1, 1});
    while (lines.next(line)) {
        std::vector<std::string_view> w = words(line);
        if (w.empty() || w[0].front() == '#') continue;
        auto fail = [&](const std::string& what) {
            throw InputError(path + ": line " + std::to_string(lines.number) + ": " + what);
        };
        if (w[0] == "newmtl") {
            in = nullptr;
            if (w.size() > 1) {
                const std::string_view n = line.substr(line.find(w[1]));
                for (size_t i = 0; i < names.size(); ++i)
                    if (names[i] == n && !found[i]) {
                        in = &out[i];
                        found[i] = true;
                        break;
                    }
            }
            continue;
        }
        if (!in) continue;
        std::array<float, 4>& c = kd[size_t(in - out.data())];
        if (w[0] == "Kd" && w.size() >= 4) {
            for (int k = 0; k < 3; ++k) {
                double v;
                if (!number_of(w[size_t(k) + 1], v)) fail("Kd needs three numbers");
                c[size_t(k)] = float(std::clamp(v, 0.0, 1.0));
            }
        } else if ((w[0] == "d" || w[0] == "Tr") && w.size() >= 2) {
            double v;
            if (!number_of(w.back(), v)) fail(std::string(w[0]) + " needs a number");
            v = std::clamp(v, 0.0, 1.0);
            c[3] = float(w[0] == "d" ? v : 1.0 - v);
        } else if (w[0] == "map_Kd" && w.size() >= 2) {
            if (w[1].front() == '-')
                fail("map_Kd option " + std::string(w[1]) +
                     " is not supported (keybake does not scale or offset texture coordinates: "
                     "bake them into the UVs in the exporter)");
            std::filesystem::path t(std::string(line.substr(line.find(w[1]))));
            if (t.is_relative()) t = std::filesystem::path(path).parent_path() / t;
            in->texture = t.lexically_normal().string();
        }
    }
    for (size_t i = 0; i < names.size(); ++i) {
        if (!found[i]) {
            warnings.push_back(path + ": no material \"" + names[i] + "\": no material");
            continue;
        }
        out[i].base_color.assign(kd[i].begin(), kd[i].end());
    }
    return out;
}

// What OpenMesh's OBJ reader drops: "vt" texture coordinates, the "f v/vt/vn" corners that
// use them (into m.corner_uvs, in face order: OpenMesh keeps the file's faces and corners,
// which read_mesh checks by counting), and the materials (mtllib + usemtl): each face gets
// the material of the usemtl before it (faces before the first: an unnamed one).
void read_obj_appearance(const FileBytes& b, const std::string& path, Mesh& m) {
    Lines lines{b.data(), b.data() + b.size};
    std::string_view line;
    std::vector<float> vt;
    std::string mtllib;
    std::vector<std::string> names;  // of the materials, in the order first used
    uint32_t current = UINT32_MAX;   // the usemtl in effect (UINT32_MAX: none yet)
    std::vector<uint32_t> face_materials;
    size_t face = 0, with_uvs = 0;
    std::vector<float> corner_uvs;
    while (lines.next(line)) {
        std::vector<std::string_view> w = words(line);
        if (w.empty()) continue;
        auto fail = [&](const std::string& what) {
            throw InputError(path + ": line " + std::to_string(lines.number) + ": " + what);
        };
        if (w[0] == "vt") {
            double u = 0, v = 0;
            if (w.size() < 2 || !number_of(w[1], u) || (w.size() > 2 && !number_of(w[2], v)))
                fail("vt needs finite numbers u [v [w]]");
            vt.insert(vt.end(), {float(u), float(v)});
        } else if (w[0] == "mtllib" && w.size() > 1 && mtllib.empty()) {
            mtllib = std::string(line.substr(line.find(w[1])));
        } else if (w[0] == "usemtl" && w.size() > 1) {
            const std::string n(line.substr(line.find(w[1])));
            auto it = std::find(names.begin(), names.end(), n);
            current = uint32_t(it - names.begin());
            if (it == names.end()) names.push_back(n);
        } else if (w[0] == "f") {
            face_materials.push_back(current);
            if (face >= m.face_count()) fail("more faces than OpenMesh read");
            const size_t n = m.face_offsets[face + 1] - m.face_offsets[face];
            if (w.size() - 1 != n)
                fail("face " + std::to_string(face) + " has " + std::to_string(w.size() - 1) +
                     " corners, OpenMesh read " + std::to_string(n));
            size_t have = 0;
            for (size_t c = 1; c < w.size(); ++c) {
                size_t slash = w[c].find('/');
                if (slash == std::string_view::npos) continue;
                std::string_view t = w[c].substr(slash + 1);
                t = t.substr(0, t.find('/'));
                if (t.empty()) continue;  // v//vn
                long long i = 0;
                std::string text(t);
                char* end = nullptr;
                i = std::strtoll(text.c_str(), &end, 10);
                const long long count = (long long)(vt.size() / 2);
                if (!end || *end || i == 0 || i > count || -i > count)
                    fail("face " + std::to_string(face) + ": texture coordinate index " + text +
                         " out of range (" + std::to_string(count) + " vt so far)");
                size_t at = size_t(i > 0 ? i - 1 : count + i);
                corner_uvs.insert(corner_uvs.end(), {vt[2 * at], vt[2 * at + 1]});
                ++have;
            }
            if (have != 0 && have != n)
                fail("face " + std::to_string(face) +
                     ": some corners have texture coordinates, "
                     "others not");
            if (have) ++with_uvs;
            if (!have) corner_uvs.insert(corner_uvs.end(), 2 * n, 0.0f);
            ++face;
        }
    }
    if (with_uvs != 0 && with_uvs != face)
        throw InputError(path + ": " + std::to_string(with_uvs) + " of " + std::to_string(face) +
                         " faces have texture coordinates: all or none must");
    if (with_uvs) m.corner_uvs = std::move(corner_uvs);
    if (mtllib.empty() || names.empty()) return;
    std::filesystem::path lib(mtllib);
    if (lib.is_relative()) lib = std::filesystem::path(path).parent_path() / lib;
    std::vector<Material> materials = read_mtl(lib.lexically_normal().string(), names, m.warnings);
    // Faces before the first usemtl: a material of no colour or texture, after the named ones.
    bool unnamed = false;
    for (uint32_t& f : face_materials)
        if (f == UINT32_MAX) f = uint32_t(materials.size()), unnamed = true;
    if (unnamed) materials.push_back({"default", {}, {}});
    m.materials = std::move(materials);
    m.face_materials = std::move(face_materials);
    compact_materials(m);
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
        return ext == ".ply" ? parse_ply(b.data(), b.size, path)
                             : parse_off(b.data(), b.size, path);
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
            FileBytes bytes = load_file(path);
            ObjCounts c = count_obj_records(bytes);
            if (c.vertices != m.vertex_count() || c.faces != m.face_count())
                throw InputError(
                    path + ": the file has " + std::to_string(c.vertices) + " vertices and " +
                    std::to_string(c.faces) + " faces, but OpenMesh's OBJ reader made " +
                    std::to_string(m.vertex_count()) + " and " + std::to_string(m.face_count()) +
                    " of them (non-manifold, duplicate or invalid faces); "
                    "export as PLY or OFF instead");
            read_obj_appearance(bytes, path, m);
        }
        return m;
    }
    throw InputError(path + ": unknown mesh file type " +
                     (ext.empty() ? std::string("(no extension)") : "\"" + ext + "\"") +
                     " (keybake reads .ply, .off, .obj, .stl, .om)");
}

}  // namespace kb

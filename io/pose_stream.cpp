// load_poses_streamed: pose 0 read whole, every other pose checked without holding it, and
// the source that reads a keyframe when the bake loop's window needs it.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <exception>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/thread_pool.h"
#include "io/inputs.h"
#include "io/mesh_reader.h"
#include "io/paths.h"

namespace kb {

namespace {

// An open file, closed on scope exit.
struct Fd {
    int fd = -1;
    explicit Fd(const std::string& path) : fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {}
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
};

// Reads [offset, offset + n) completely, or returns false.
bool read_at(int fd, char* to, size_t n, uint64_t offset) {
    while (n > 0) {
        ssize_t got = ::pread(fd, to, n, off_t(offset));
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) return false;
        to += got, n -= size_t(got), offset += uint64_t(got);
    }
    return true;
}

// Where a binary PLY's face section starts: the header (its bytes, through the newline after
// end_header) and the offset of the first byte after the records of the elements before
// "face", when all of those have fixed-size records. The file's size too.
struct PlyLayout {
    std::string header;
    uint64_t faces_at = 0;
    uint64_t size = 0;
    // The vertex records (before the faces) and, in each, the texture coordinate properties
    // (offset, bytes): static like the faces, compared too.
    uint64_t vertices_at = 0, vertex_stride = 0, vertex_count = 0;
    std::vector<std::pair<uint32_t, uint32_t>> uv_fields;
};

// The property names the PLY reader takes for texture coordinates (io/ply_reader.cpp).
bool is_uv_name(const std::string& n) {
    return n == "s" || n == "u" || n == "texture_u" || n == "texture_s" || n == "t" || n == "v" ||
           n == "texture_v" || n == "texture_t";
}

int ply_type_size(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
        t == "float32")
        return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
}

// Nothing for a file that is not such a PLY (ASCII, a list before the faces, no face
// element, no end_header in the first MiB): it is then read whole.
std::optional<PlyLayout> binary_ply_layout(int fd) {
    struct stat st;
    if (fd < 0 || ::fstat(fd, &st) != 0) return std::nullopt;
    PlyLayout layout;
    layout.size = uint64_t(st.st_size);
    constexpr size_t kMaxHeader = size_t(1) << 20;
    std::string& h = layout.header;
    size_t end = std::string::npos;
    for (size_t have = 0; have < kMaxHeader && end == std::string::npos;) {
        const size_t want = std::min<size_t>(std::max<size_t>(4096, have), kMaxHeader - have);
        h.resize(have + want);
        ssize_t got = ::pread(fd, h.data() + have, want, off_t(have));
        if (got <= 0) return std::nullopt;
        h.resize(have + size_t(got));
        const size_t from = have > 16 ? have - 16 : 0;
        have = h.size();
        size_t at = h.find("end_header", from);
        while (at != std::string::npos && at > 0 && h[at - 1] != '\n')
            at = h.find("end_header", at + 1);
        if (at == std::string::npos) continue;
        size_t nl = h.find('\n', at);
        if (nl == std::string::npos) {
            if (have >= layout.size) return std::nullopt;
            continue;
        }
        end = nl + 1;
    }
    if (end == std::string::npos) return std::nullopt;
    h.resize(end);
    if (!h.starts_with("ply")) return std::nullopt;

    std::istringstream lines(h);
    std::string line;
    bool binary = false, lists = false, counting = true, vertex = false;
    uint64_t offset = end, count = 0, stride = 0;
    std::vector<std::pair<uint32_t, uint32_t>> uvs;  // of the element being described
    auto close_element = [&]() -> bool {  // adds the element just described before "face"
        if (!counting) return !(vertex && !uvs.empty());  // UVs after the faces: read whole
        if (lists) return false;
        if (stride != 0 && count > (UINT64_MAX - offset) / stride) return false;
        if (vertex) {
            layout.vertices_at = offset, layout.vertex_stride = stride;
            layout.vertex_count = count, layout.uv_fields = uvs;
        }
        offset += count * stride;
        return true;
    };
    bool in_element = false, found = false;
    while (std::getline(lines, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string w;
        words >> w;
        if (w == "format") {
            std::string f;
            words >> f;
            binary = f == "binary_little_endian" || f == "binary_big_endian";
        } else if (w == "element") {
            if (in_element && !close_element()) return std::nullopt;
            std::string name, n;
            words >> name >> n;
            uint64_t c = 0;
            auto r = std::from_chars(n.data(), n.data() + n.size(), c);
            if (r.ec != std::errc() || r.ptr != n.data() + n.size()) return std::nullopt;
            if (name == "face" && counting) {
                counting = false;
                found = true;
            }
            in_element = true;
            vertex = name == "vertex";
            count = c, stride = 0, lists = false;
            uvs.clear();
        } else if (w == "property" && in_element) {
            std::string type, name;
            words >> type;
            if (type == "list") {
                lists = true;
            } else {
                int size = ply_type_size(type);
                if (size == 0 || stride > 65536) return std::nullopt;
                words >> name;
                if (is_uv_name(name)) uvs.emplace_back(uint32_t(stride), uint32_t(size));
                stride += uint64_t(size);
            }
        }
    }
    if (in_element && !close_element()) return std::nullopt;
    if (!binary || !found || offset > layout.size) return std::nullopt;
    layout.faces_at = offset;
    return layout;
}

// Pose 0's face section and texture coordinates, what the other poses' are compared with.
struct FaceBytes {
    PlyLayout layout;
    std::string bytes;  // [faces_at, size) of pose 0
    std::string uvs;    // the texture coordinate fields of each vertex record, in order
};

// The texture coordinate fields of every vertex record, read in chunks of records.
bool uv_bytes(int fd, const PlyLayout& layout, std::string& out) {
    out.clear();
    if (layout.uv_fields.empty()) return true;
    const size_t stride = size_t(layout.vertex_stride);
    const size_t per_chunk = std::max<size_t>(1, (size_t(1) << 22) / stride);
    std::string chunk;
    for (uint64_t v = 0; v < layout.vertex_count; v += per_chunk) {
        const size_t n = size_t(std::min<uint64_t>(per_chunk, layout.vertex_count - v));
        chunk.resize(n * stride);
        if (!read_at(fd, chunk.data(), chunk.size(), layout.vertices_at + v * stride)) return false;
        for (size_t i = 0; i < n; ++i)
            for (const auto& [at, size] : layout.uv_fields)
                out.append(chunk.data() + i * stride + at, size);
    }
    return true;
}

std::optional<FaceBytes> face_bytes(const std::string& path) {
    Fd file(path);
    std::optional<PlyLayout> layout = binary_ply_layout(file.fd);
    if (!layout) return std::nullopt;
    FaceBytes f{*layout, std::string(size_t(layout->size - layout->faces_at), '\0'), {}};
    if (!read_at(file.fd, f.bytes.data(), f.bytes.size(), layout->faces_at)) return std::nullopt;
    if (!uv_bytes(file.fd, *layout, f.uvs)) return std::nullopt;
    return f;
}

// True when the pose at `path` is pose 0's header, face section and per-vertex texture
// coordinates byte for byte: its faces, texture coordinates, materials and colour properties
// are pose 0's.
bool same_face_bytes(const std::string& path, const FaceBytes& first) {
    Fd file(path);
    std::optional<PlyLayout> layout = binary_ply_layout(file.fd);
    if (!layout || layout->header != first.layout.header || layout->size != first.layout.size ||
        layout->faces_at != first.layout.faces_at)
        return false;
    constexpr size_t kChunk = size_t(1) << 22;
    std::string chunk(std::min(kChunk, first.bytes.size()), '\0');
    for (size_t at = 0; at < first.bytes.size(); at += kChunk) {
        const size_t n = std::min(kChunk, first.bytes.size() - at);
        if (!read_at(file.fd, chunk.data(), n, layout->faces_at + at)) return false;
        if (std::memcmp(chunk.data(), first.bytes.data() + at, n) != 0) return false;
    }
    std::string uvs;
    return uv_bytes(file.fd, *layout, uvs) && uvs == first.uvs;
}

// Reads keyframe k from its file when the window asks, checked again against pose 0 (it is
// cheap next to reading, and a file may have been replaced since the check), extended by the
// vertices split_corner_uvs added.
class FileKeySource final : public KeySource {
public:
    FileKeySource(std::vector<std::string> paths, Mesh first, size_t vertices,
                  std::vector<uint32_t> split_sources, bool blend_colors)
        : paths_(std::move(paths)),
          first_(std::move(first)),
          vertices_(vertices),
          split_sources_(std::move(split_sources)),
          blend_colors_(blend_colors) {}

    void read(size_t k, std::span<float> positions, std::span<float> colors) const override {
        Mesh mesh = read_mesh(paths_.at(k));
        resolve_textures(mesh, paths_[k], false);
        check_same_topology(first_, vertices_, paths_[0], mesh, paths_[k]);
        copy(mesh.positions, 3, positions);
        if (!blend_colors_) return;
        if (!mesh.has_colors())
            throw InputError(paths_[k] + ": no vertex colours any more (the file changed while " +
                             "it was baked)");
        copy(mesh.colors, 4, colors);
    }

private:
    void copy(const std::vector<float>& from, size_t n, std::span<float> to) const {
        if (to.size() != from.size() + n * split_sources_.size())
            throw std::logic_error("FileKeySource: arrays of another size");
        std::copy(from.begin(), from.end(), to.begin());
        float* added = to.data() + from.size();
        for (uint32_t v : split_sources_)
            for (size_t c = 0; c < n; ++c) *added++ = from[n * v + c];
    }

    std::vector<std::string> paths_;
    Mesh first_;  // pose 0's faces, texture coordinates and materials as read (no positions)
    size_t vertices_;
    std::vector<uint32_t> split_sources_;
    bool blend_colors_;
};

}  // namespace

PoseSet load_poses_streamed(const std::vector<std::string>& paths, ThreadPool& pool,
                            std::vector<std::string>& warnings) {
    if (paths.empty()) throw InputError("no poses");
    Mesh mesh = read_mesh(paths[0]);
    if (mesh.vertex_count() == 0) throw InputError(paths[0] + ": no vertices (nothing to bake)");
    resolve_textures(mesh, paths[0], true);
    Mesh first;  // what the other poses are compared with
    first.face_offsets = mesh.face_offsets;
    first.face_indices = mesh.face_indices;
    first.uvs = mesh.uvs;
    first.corner_uvs = mesh.corner_uvs;
    first.materials = mesh.materials;
    first.face_materials = mesh.face_materials;
    const size_t m = mesh.vertex_count();
    const bool first_colors = mesh.has_colors();

    // Every other pose, one file per thread: its face bytes, or read whole and compared.
    const size_t p = paths.size();
    std::optional<FaceBytes> first_faces = face_bytes(paths[0]);
    std::vector<char> has_colors(p, first_colors);
    std::vector<std::exception_ptr> errors(p);
    pool.run(p - 1, [&](size_t i) {
        const size_t k = i + 1;
        try {
            if (first_faces && same_face_bytes(paths[k], *first_faces)) return;
            Mesh other = read_mesh(paths[k]);
            resolve_textures(other, paths[k], false);
            check_same_topology(first, m, paths[0], other, paths[k]);
            has_colors[k] = other.has_colors();
        } catch (...) {
            errors[k] = std::current_exception();
        }
    });
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
    first_faces.reset();

    // Colours blend when every pose has them; the warnings load_poses gives otherwise.
    bool all_colors = first_colors;
    for (size_t k = 1; k < p; ++k) {
        if (all_colors && !has_colors[k]) {
            all_colors = false;
            warnings.push_back(paths[k] + ": no vertex colours; using " + paths[0] +
                               "'s colours for every frame");
        } else if (!first_colors && has_colors[k]) {
            warnings.push_back(paths[k] + ": vertex colours ignored (" + paths[0] + " has none)");
        }
    }

    PoseSet set;
    add_pose(set, std::move(mesh), paths[0]);
    split_corner_uvs(set);
    set.names = paths;
    set.streamed_keys = p;
    set.streamed_colors_blend = all_colors && p > 1;
    set.source = std::make_shared<FileKeySource>(paths, std::move(first), m, set.split_sources,
                                                 set.streamed_colors_blend);
    return set;
}

}  // namespace kb

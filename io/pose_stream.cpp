// load_poses_streamed: pose 0 read whole, every other pose checked without holding it, and
// the source that reads a keyframe when the bake loop's window needs it.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include "core/error.h"
#include "core/thread_pool.h"
#include "io/inputs.h"
#include "io/mesh_reader.h"
#include "io/paths.h"
#include "io/ply_types.h"
#include "io/text_scan.h"
#include "io/vertex_lines.h"

namespace kb {

namespace {

// What a regular file's metadata says of its bytes, as make and rsync read it: a write
// changes its modification and change times, a replacement its inode. Two equal stamps of a
// file taken at different times mean the same bytes, unless it was written within a
// timestamp's granularity of the first (its times would not move): only a stamp of a file
// untouched for 2 s before it was taken is kept (`settled`), like git's racy entries. (The
// file's times come from its file system's clock: on a network file system whose clock runs
// 2 s or more behind this machine's, a fresh file can look settled.)
struct FileStamp {
    dev_t dev = 0;
    ino_t ino = 0;
    off_t size = 0;
    timespec mtime{}, ctime{};

    static std::optional<FileStamp> settled(const struct stat& st) {
        timespec now{};
        clock_gettime(CLOCK_REALTIME, &now);
        auto older = [&](const timespec& t) {  // by 2 s: FAT keeps times in 2 s steps
            return (now.tv_sec - t.tv_sec) * 1000000000LL + (now.tv_nsec - t.tv_nsec) >=
                   2000000000LL;
        };
        if (!older(st.st_mtim) || !older(st.st_ctim)) return std::nullopt;
        return of(st);
    }
    static FileStamp of(const struct stat& st) {
        return FileStamp{st.st_dev, st.st_ino, st.st_size, st.st_mtim, st.st_ctim};
    }
    bool operator==(const FileStamp& o) const {
        auto same = [](const timespec& a, const timespec& b) {
            return a.tv_sec == b.tv_sec && a.tv_nsec == b.tv_nsec;
        };
        return dev == o.dev && ino == o.ino && size == o.size && same(mtime, o.mtime) &&
               same(ctime, o.ctime);
    }
};

// A file open for reading, closed on scope exit, with its size when it is a regular file
// (unset when it could not be opened or is not one: a pipe or a device is read whole) and
// its settled stamp, if it has one.
struct Fd {
    int fd = -1;
    std::optional<uint64_t> size;
    std::optional<FileStamp> stamp;
    explicit Fd(const std::string& path) : fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
        struct stat st;
        if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return;
        size = uint64_t(st.st_size);
        stamp = FileStamp::settled(st);
    }
    // True when the file has a settled stamp, and it is `checked`.
    bool unchanged_since(const std::optional<FileStamp>& checked) const {
        return checked && stamp && *stamp == *checked;
    }
    // The settled stamp taken at open when the file still has it (nothing wrote to it while
    // it was read), else nothing: what a check that read it records.
    std::optional<FileStamp> stamp_if_unchanged() const {
        struct stat st;
        if (!stamp || ::fstat(fd, &st) != 0 || !(FileStamp::of(st) == *stamp)) return std::nullopt;
        return stamp;
    }
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
};

// This thread's buffer number `which` of at least `n` bytes, reused from call to call: a
// fresh one each time would be zero-filled and page-faulted in again for every file.
// Buffer 0 holds what is read from a file, buffer 1 what is gathered from it.
char* scratch(size_t n, int which = 0) {
    thread_local std::unique_ptr<char[]> buffer[2];
    thread_local size_t size[2] = {0, 0};
    if (n > size[which]) {
        buffer[which].reset(new char[n]);
        size[which] = n;
    }
    return buffer[which].get();
}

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

// True when the n bytes of the file open at `fd` from `offset` are `want`'s, read 256 KiB at
// a time into the thread's buffer 0.
bool same_bytes_at(int fd, uint64_t offset, const char* want, size_t n) {
    constexpr size_t kChunk = size_t(1) << 18;
    char* chunk = scratch(kChunk);
    for (size_t done = 0; done < n; done += kChunk) {
        const size_t k = std::min(kChunk, n - done);
        if (!read_at(fd, chunk, k, offset + done) || std::memcmp(chunk, want + done, k) != 0)
            return false;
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
    // Every scalar property of the vertex element: name, type, offset in the record.
    struct Field {
        std::string name;
        ply::Type type;
        uint32_t offset;
    };
    std::vector<Field> vertex_fields;
    bool little_endian = false;
};

constexpr size_t kMaxPlyHeader = size_t(1) << 20;

// Where the header at the start of `prefix` ends (just past the newline after an end_header
// that begins a line), or npos when `prefix` holds no such line.
size_t ply_header_end(std::string_view prefix) {
    size_t at = prefix.find("end_header");
    while (at != std::string_view::npos && at > 0 && prefix[at - 1] != '\n')
        at = prefix.find("end_header", at + 1);
    if (at == std::string_view::npos) return std::string_view::npos;
    const size_t nl = prefix.find('\n', at);
    return nl == std::string_view::npos ? nl : nl + 1;
}

std::optional<PlyLayout> binary_ply_layout_of(std::string header, uint64_t file_size);

// Nothing for a file that is not such a PLY (ASCII, a list before the faces, no face
// element, no end_header in the first MiB): it is then read whole.
std::optional<PlyLayout> binary_ply_layout(const Fd& file) {
    if (!file.size) return std::nullopt;
    std::string h;
    size_t end = std::string::npos;
    for (size_t have = 0; have < kMaxPlyHeader && end == std::string::npos;) {
        const size_t want = std::min<size_t>(std::max<size_t>(4096, have), kMaxPlyHeader - have);
        h.resize(have + want);
        ssize_t got = ::pread(file.fd, h.data() + have, want, off_t(have));
        if (got <= 0) return std::nullopt;
        h.resize(have + size_t(got));
        have = h.size();
        end = ply_header_end(h);
        if (end == std::string::npos && have >= *file.size) return std::nullopt;
    }
    if (end == std::string::npos) return std::nullopt;
    h.resize(end);
    return binary_ply_layout_of(std::move(h), *file.size);
}

// The same for a file in memory.
std::optional<PlyLayout> binary_ply_layout(std::string_view file) {
    const size_t end = ply_header_end(file.substr(0, kMaxPlyHeader));
    if (end == std::string_view::npos) return std::nullopt;
    return binary_ply_layout_of(std::string(file.substr(0, end)), file.size());
}

// The layout a PLY header (through the newline after end_header) gives a file of `size`
// bytes.
std::optional<PlyLayout> binary_ply_layout_of(std::string header, uint64_t file_size) {
    PlyLayout layout;
    layout.size = file_size;
    layout.header = std::move(header);
    const std::string& h = layout.header;
    const size_t end = h.size();
    if (!h.starts_with("ply")) return std::nullopt;

    std::istringstream lines(h);
    std::string line;
    bool binary = false, lists = false, counting = true, vertex = false;
    uint64_t offset = end, count = 0, stride = 0;
    std::vector<std::pair<uint32_t, uint32_t>> uvs;  // of the element being described
    std::vector<PlyLayout::Field> fields;
    auto close_element = [&]() -> bool {  // adds the element just described before "face"
        if (!counting) return !(vertex && !uvs.empty());  // UVs after the faces: read whole
        if (lists) return false;
        if (stride != 0 && count > (UINT64_MAX - offset) / stride) return false;
        if (vertex) {
            layout.vertices_at = offset, layout.vertex_stride = stride;
            layout.vertex_count = count, layout.uv_fields = uvs;
            layout.vertex_fields = fields;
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
            layout.little_endian = f == "binary_little_endian";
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
            fields.clear();
        } else if (w == "property" && in_element) {
            std::string type, name;
            words >> type;
            if (type == "list") {
                lists = true;
            } else {
                ply::Type t;
                if (!ply::parse_type(type, t) || stride > 65536) return std::nullopt;
                const uint32_t bytes = uint32_t(ply::type_size(t));
                words >> name;
                if (is_ply_uv_name(name)) uvs.emplace_back(uint32_t(stride), bytes);
                fields.push_back({name, t, uint32_t(stride)});
                stride += uint64_t(bytes);
            }
        }
    }
    if (in_element && !close_element()) return std::nullopt;
    if (!binary || !found || offset > layout.size) return std::nullopt;
    layout.faces_at = offset;
    return layout;
}

// Pose 0's whole file, then 64 zero bytes (take_vertex_lines reads 64-byte blocks), or
// nothing.
struct WholeFile {
    static constexpr size_t kPadding = 64;
    std::unique_ptr<char[]> bytes;
    std::string_view text;
};
std::optional<WholeFile> read_whole(const std::string& path) {
    Fd file(path);
    if (!file.size) return std::nullopt;
    const size_t size = size_t(*file.size);
    WholeFile whole{std::unique_ptr<char[]>(new char[size + WholeFile::kPadding]), {}};
    if (!read_at(file.fd, whole.bytes.get(), size, 0)) return std::nullopt;
    std::memset(whole.bytes.get() + size, 0, WholeFile::kPadding);
    whole.text = std::string_view(whole.bytes.get(), size);
    return whole;
}

// The texture coordinate fields of a binary PLY's vertex records, adjacent ones as one run:
// (offset in a record, bytes).
std::vector<std::pair<uint32_t, uint32_t>> uv_runs(const PlyLayout& layout) {
    std::vector<std::pair<uint32_t, uint32_t>> runs;
    for (const auto& [at, size] : layout.uv_fields)
        if (!runs.empty() && runs.back().first + runs.back().second == at)
            runs.back().second += size;
        else
            runs.emplace_back(at, size);
    return runs;
}

// Pose 0's texture coordinate fields, vertex v's runs at `base` + v * `stride`, one after the
// other from `at[r]` on: in its records (at: the runs' offsets) or packed (stride: their bytes).
struct UvRecords {
    const char* base = nullptr;
    size_t stride = 0;
    std::vector<uint32_t> at;
};

// Pose 0 as a binary PLY read whole (read_whole's): its layout, and in its file the face
// section and the vertex records, whose texture coordinate fields and face bytes the other
// poses' are compared with. Pose 0 is parsed from the same bytes.
struct FaceBytes {
    PlyLayout layout;
    WholeFile file;
    const char* faces = nullptr;  // [faces_at, size) of the file
    size_t size = 0;
    const char* vertices = nullptr;  // the vertex records

    UvRecords uvs() const {
        UvRecords r{vertices, size_t(layout.vertex_stride), {}};
        for (const auto& [at, bytes] : uv_runs(layout)) r.at.push_back(at);
        return r;
    }
};

// `file` taken into its FaceBytes (and left empty) when it is such a PLY, else left alone.
std::optional<FaceBytes> face_bytes_of(std::optional<WholeFile>& file) {
    if (!file) return std::nullopt;
    std::optional<PlyLayout> layout = binary_ply_layout(file->text);
    if (!layout) return std::nullopt;
    // The vertex records too (binary_ply_layout_of says where the faces start, after them).
    if (layout->vertices_at + layout->vertex_count * layout->vertex_stride > layout->faces_at)
        return std::nullopt;
    const char* bytes = file->text.data();
    const size_t at = size_t(layout->faces_at), size = size_t(layout->size - layout->faces_at);
    const char* vertices = bytes + layout->vertices_at;
    FaceBytes f{std::move(*layout), std::move(*file), bytes + at, size, vertices};
    file.reset();
    return f;
}

// What is kept of a binary PLY pose 0 once its file is let go: its layout and face section
// (which the keyframes' faces are compared with again as they are read) and, for a check of
// the poses the bake does not read while it runs, its texture coordinate fields, packed.
struct BinaryFirst {
    PlyLayout layout;
    std::shared_ptr<const char[]> faces;
    size_t faces_size = 0;
    std::unique_ptr<char[]> packed_uvs;  // or none

    static std::shared_ptr<const BinaryFirst> of(const FaceBytes& f, bool with_uvs) {
        auto b = std::make_shared<BinaryFirst>();
        b->layout = f.layout;
        std::shared_ptr<char[]> faces(new char[f.size]);
        std::memcpy(faces.get(), f.faces, f.size);
        b->faces = std::move(faces), b->faces_size = f.size;
        const size_t stride = b->uv_bytes(), m = size_t(f.layout.vertex_count);
        if (with_uvs && stride > 0) {
            b->packed_uvs.reset(new char[m * stride]);
            const auto runs = uv_runs(f.layout);
            const size_t record = size_t(f.layout.vertex_stride);
            for (size_t v = 0; v < m; ++v) {
                char* to = b->packed_uvs.get() + v * stride;
                for (const auto& [at, bytes] : runs)
                    std::memcpy(to, f.vertices + v * record + at, bytes), to += bytes;
            }
        }
        return b;
    }
    size_t uv_bytes() const {
        size_t n = 0;
        for (const auto& [at, bytes] : layout.uv_fields) n += bytes;
        return n;
    }
    // Its texture coordinates, packed (only when made with them).
    UvRecords uvs() const {
        UvRecords r{packed_uvs.get(), uv_bytes(), {}};
        uint32_t at = 0;
        for (const auto& [offset, bytes] : uv_runs(layout)) r.at.push_back(at), at += bytes;
        return r;
    }
};

// True when the n bytes at a and b are equal: inline, 8 bytes at a time (a record's few
// texture coordinate bytes, where a call to memcmp would cost more than the compare).
inline bool same_few_bytes(const char* a, const char* b, uint32_t n) {
    for (; n >= 8; a += 8, b += 8, n -= 8) {
        uint64_t x, y;
        std::memcpy(&x, a, 8), std::memcpy(&y, b, 8);
        if (x != y) return false;
    }
    for (; n > 0; ++a, ++b, --n)
        if (*a != *b) return false;
    return true;
}

// True when every vertex record's texture coordinate fields in the file open at `fd`, laid
// out as `layout`, are `first`'s (pose 0's, with that layout): read 256 KiB of records at a
// time into the thread's buffer 0, adjacent fields compared as one.
bool same_uv_fields(int fd, const PlyLayout& layout, const UvRecords& first) {
    if (layout.uv_fields.empty()) return true;
    const std::vector<std::pair<uint32_t, uint32_t>> runs = uv_runs(layout);
    if (runs.size() != first.at.size() || !first.base) return false;
    const size_t stride = size_t(layout.vertex_stride);
    const size_t per_chunk = std::max<size_t>(1, (size_t(1) << 18) / stride);
    char* chunk = scratch(per_chunk * stride);
    for (uint64_t v = 0; v < layout.vertex_count; v += per_chunk) {
        const size_t n = size_t(std::min<uint64_t>(per_chunk, layout.vertex_count - v));
        if (!read_at(fd, chunk, n * stride, layout.vertices_at + v * stride)) return false;
        const char* want = first.base + v * first.stride;
        for (size_t i = 0; i < n; ++i)
            for (size_t r = 0; r < runs.size(); ++r)
                if (!same_few_bytes(chunk + i * stride + runs[r].first,
                                    want + i * first.stride + first.at[r], runs[r].second))
                    return false;
    }
    return true;
}

// True when the pose at `path` is pose 0's header (`layout`), face section (`faces`, `size`
// bytes) and per-vertex texture coordinates (`uvs`) byte for byte: its faces, texture
// coordinates, materials and colour properties are pose 0's.
bool same_face_bytes(const std::string& path, const PlyLayout& first, const char* faces,
                     size_t size, const UvRecords& uvs, std::optional<FileStamp>& stamp) {
    Fd file(path);
    std::optional<PlyLayout> layout = binary_ply_layout(file);
    if (!layout || layout->header != first.header || layout->size != first.size ||
        layout->faces_at != first.faces_at)
        return false;
    if (!same_bytes_at(file.fd, layout->faces_at, faces, size) ||
        !same_uv_fields(file.fd, *layout, uvs))
        return false;
    stamp = file.stamp_if_unchanged();
    return true;
}

// The layout of the text pose `file` read from `path`, by the reader its extension picks.
std::optional<VertexLines> text_layout(const std::string& extension, std::string_view file) {
    if (extension == ".ply") return ascii_ply_layout(file);
    if (extension == ".off") return ascii_off_layout(file);
    return std::nullopt;
}

// Pose 0 as an ASCII PLY or OFF taken line by line: its layout, its texture coordinate text
// and its tail, what the other poses' are compared with, and its file, parsed from there.
struct AsciiFirst {
    std::string path;
    std::string extension;  // ".ply" or ".off": the reader the others must go to
    VertexLines lines;
    std::string uvs, tail;
    std::optional<WholeFile> file;

    // Pose 0 parsed from the bytes read for its check (as read_mesh would parse them),
    // which are then let go.
    Mesh parse() {
        const std::string_view text = file->text;
        Mesh mesh = extension == ".ply" ? parse_ply(text.data(), text.size(), path)
                                        : parse_off(text.data(), text.size(), path);
        file.reset();
        return mesh;
    }
};

// Pose 0 as an ASCII PLY or OFF from its file `whole` (read_whole's), without the file.
std::optional<AsciiFirst> ascii_first_of(const std::string& path, const WholeFile& whole) {
    const std::string extension = lower_extension(path);
    const std::string_view file = whole.text;
    std::optional<VertexLines> lines = text_layout(extension, file);
    if (!lines) return std::nullopt;
    AsciiFirst first{path, extension, std::move(*lines), {}, {}, {}};
    const char* end = file.data() + file.size();
    UvText uv = UvText::collect(first.uvs);
    const char* tail =
        take_vertex_lines(file.data() + first.lines.header.size(), end, first.lines, uv);
    if (!tail) return std::nullopt;
    first.tail.assign(tail, end);
    return first;
}

// A PLY or an OFF: read by keybake's own readers, from a file read whole.
bool own_format(const std::string& path) {
    const std::string extension = lower_extension(path);
    return extension == ".ply" || extension == ".off";
}

// Walks the vertex lines of the text pose open at `fd` (`size` bytes, laid out as `lines`,
// whose header it must begin with) a 256 KiB chunk at a time in the thread's buffer, which
// stays in cache: `step(from, end, want, taken)` is handed each chunk's whole lines [from,
// end) (`end` just after a '\n', 64 readable bytes after it), takes at most `want` of them,
// sets `taken` and returns where it stopped (null: a line is not so). Returns the offset of
// the tail and its first bytes, already read (in that buffer, until the thread's next walk
// or scratch(...)), or nothing when the header differs, `step` says no or the file ends first.
struct Walked {
    uint64_t tail = 0;
    std::string_view read;
};
// True when the file open at `fd` (`size` bytes) holds `tail` from the walk's tail on: its
// first bytes from the walk's buffer, the rest read.
bool same_tail(int fd, uint64_t size, const Walked& walked, const std::string& tail) {
    if (size - walked.tail != tail.size()) return false;
    const size_t have = std::min(walked.read.size(), tail.size());
    return std::memcmp(walked.read.data(), tail.data(), have) == 0 &&
           same_bytes_at(fd, walked.tail + have, tail.data() + have, tail.size() - have);
}

template <class Step>
std::optional<Walked> walk_vertex_lines(int fd, uint64_t size, const VertexLines& lines,
                                        Step&& step) {
    constexpr size_t kChunk = size_t(1) << 18, kPadding = 64;
    // A '\n' before the buffer: the walk looks back from a line's start.
    char* buffer = scratch(1 + kChunk + kPadding) + 1;
    buffer[-1] = '\n';
    uint64_t at = 0;  // the file offset of buffer[0]
    size_t have = 0, pos = 0;
    // Moves [pos, have) to the front and reads after it; false when nothing more can be read.
    auto refill = [&]() {
        const size_t left = have - pos;
        std::memmove(buffer, buffer + pos, left);
        at += pos, pos = 0, have = left;
        const size_t n = size_t(std::min<uint64_t>(kChunk - have, size - (at + have)));
        if (n == 0 || !read_at(fd, buffer + have, n, at + have)) return false;
        have += n;
        std::memset(buffer + have, 0, kPadding);
        return true;
    };
    if (!refill() || have < lines.header.size() ||
        std::memcmp(buffer, lines.header.data(), lines.header.size()) != 0)
        return std::nullopt;
    pos = lines.header.size();
    for (uint64_t taken = 0; taken < lines.vertex_count;) {
        const void* nl = have > pos ? memrchr(buffer + pos, '\n', have - pos) : nullptr;
        if (nl) {
            const char* end = static_cast<const char*>(nl) + 1;
            uint64_t n = 0;
            const char* from = buffer + pos;
            const char* stop = step(from, end, lines.vertex_count - taken, n);
            if (!stop) return std::nullopt;
            taken += n, pos = size_t(stop - buffer);
            if (taken == lines.vertex_count) break;
        }
        if (!refill()) return std::nullopt;  // the file ends, or a line longer than a chunk
    }
    return Walked{at + pos, std::string_view(buffer + pos, have - pos)};
}

// True when the pose at `path` is an ASCII PLY or OFF (as pose 0) with pose 0's header,
// vertex lines of plain numbers with pose 0's texture coordinate text, and pose 0's tail
// byte for byte: its counts, faces, texture coordinates, materials and colour properties
// are pose 0's, and every vertex value reads (its positions are read when it enters the
// window, and only they, when the file is as `stamp` says it was checked). With
// Check::tokens, for a pose no frame reads, its vertex lines need only be vertex records to
// its reader (the declared number of tokens), whatever their values: `stamp` is left unset.
bool same_ascii_pose(const std::string& path, const AsciiFirst& first,
                     std::optional<FileStamp>& stamp, Check check = Check::values) {
    if (lower_extension(path) != first.extension) return false;
    Fd file(path);
    if (!file.size) return false;
    const uint64_t size = *file.size;
    UvText uv = UvText::compare(first.uvs);
    std::optional<Walked> walked =
        walk_vertex_lines(file.fd, size, first.lines,
                          [&](const char* from, const char* end, uint64_t want, uint64_t& taken) {
                              return take_vertex_lines(from, end, want, first.lines, uv, taken,
                                                       Blocks::fastest, check);
                          });
    if (!walked || !uv.complete() || !same_tail(file.fd, size, *walked, first.tail)) return false;
    if (check == Check::values) stamp = file.stamp_if_unchanged();
    return true;
}

// How to take positions (and colours) straight out of the vertex lines of a text pose laid
// out as pose 0 is (an ASCII PLY or OFF, checked before the first frame by its text), giving
// exactly what its reader gives: each token through the last of x, y, z (and the colours)
// read by the reader's own number parsers, coordinates rounded to float, colours as the
// reader scales them (integers / their type's maximum, clamped to [0, 1]). The rest of the
// line is passed over when the file is as it was checked (its stamp; nothing from it is
// used), else checked again as the check did, and the faces compared again. Unset
// when pose 0 is not such a file, or x, y or z is not a float or double property (then
// every keyframe is read by read_mesh).
struct TextDecoder {
    // Pose 0's layout and tail, from its first face line on (shared with the check of the
    // poses the bake does not read, while it runs).
    std::shared_ptr<const AsciiFirst> first;
    bool colors = false;  // red, green, blue (and alpha) read too
    size_t last = 0;      // the last property read on each line

    static std::optional<TextDecoder> make(std::shared_ptr<const AsciiFirst> first, bool colors) {
        const VertexLines& l = first->lines;
        size_t last = 0;
        for (int c = 0; c < 3; ++c) {
            if (l.xyz[c] < 0 || !l.props[size_t(l.xyz[c])].real) return std::nullopt;
            last = std::max(last, size_t(l.xyz[c]));
        }
        if (colors) {
            for (int c = 0; c < 3; ++c)
                if (l.color[c] < 0) return std::nullopt;
            for (int c = 0; c < 4; ++c)
                if (l.color[c] >= 0) last = std::max(last, size_t(l.color[c]));
        }
        return TextDecoder{std::move(first), colors, last};
    }

    // Keyframe `path` into positions (3 m) and, when colours blend, colours (4 m), or false
    // when its header, line count or tail is not pose 0's, or a value read is not one its
    // reader takes (read_mesh then reads it and says why).
    bool read(const std::string& path, float* positions, float* rgba,
              const std::optional<FileStamp>& checked) const {
        const std::string& extension = first->extension;
        const VertexLines& lines = first->lines;
        const std::string& tail = first->tail;
        if (lower_extension(path) != extension || colors != (rgba != nullptr)) return false;
        Fd file(path);
        if (!file.size) return false;
        const uint64_t size = *file.size;
        // What each property through `last` is to the decoder: 0..2 x y z, 3..6 a colour.
        int role[64];
        if (last >= std::size(role)) return false;
        std::fill(role, role + last + 1, -1);
        for (int c = 0; c < 3; ++c) role[lines.xyz[c]] = c;
        for (int c = 0; colors && c < 4; ++c)
            if (lines.color[c] >= 0) role[lines.color[c]] = 3 + c;
        float* to = positions;
        float* color = rgba;
        // A file as it was checked has its lines read through x y z (and the colours) only;
        // any other (written to since, or never stamped) has every line checked again first,
        // as the check did, so that it is what its reader would take.
        const bool as_checked = file.unchanged_since(checked);
        UvText uv = UvText::ignore();
        std::optional<Walked> walked = walk_vertex_lines(
            file.fd, size, lines,
            [&](const char* from, const char* end, uint64_t want, uint64_t& taken) -> const char* {
                if (!as_checked) {
                    uint64_t n = 0;
                    const char* stop = take_vertex_lines(from, end, want, lines, uv, n);
                    if (!stop) return nullptr;
                    end = stop, want = n;
                }
                scan::Cursor c{from, end};
                for (taken = 0; taken < want && !c.at_end(); ++taken) {
                    if (colors) color[3] = 1.0f;  // no alpha: opaque
                    for (size_t k = 0; k <= last; ++k) {
                        const VertexLines::Prop& prop = lines.props[k];
                        c.skip_blanks();
                        double value;
                        if (prop.real) {
                            if (!c.take_double(value) || std::fabs(value) > FLT_MAX) return nullptr;
                        } else {
                            int64_t i;
                            if (!c.take_int(i) || i < prop.lo || i > prop.hi) return nullptr;
                            value = double(i) / double(prop.hi);
                        }
                        if (role[k] >= 3)
                            color[role[k] - 3] = float(std::fmin(1.0, std::fmax(0.0, value)));
                        else if (role[k] >= 0)
                            to[role[k]] = float(value);
                    }
                    to += 3;
                    if (colors) color += 4;
                    c.skip_line();
                }
                return c.p;
            });
        if (!walked || size - walked->tail != tail.size() ||
            size_t(to - positions) != 3 * lines.vertex_count)
            return false;
        // The faces on, pose 0's still, unless the file is as it was checked (and nothing
        // wrote to it while it was read here: else read_mesh reads it again).
        if (as_checked) return file.stamp_if_unchanged().has_value();
        return same_tail(file.fd, size, *walked, tail);
    }
};

// How to take positions (and colours) straight out of the vertex records of a binary PLY
// laid out as pose 0 is, giving exactly what io/ply_reader.cpp gives: float x y z, colours
// as uchar (/ 255) or float (clamped to [0, 1]), the first property of each name winning.
// Unset when pose 0 is not such a file (then every keyframe is read by read_mesh).
struct VertexDecoder {
    PlyLayout layout;  // pose 0's
    uint32_t xyz[3] = {0, 0, 0};
    int color[4] = {-1, -1, -1, -1};  // offsets, -1: none (alpha: 1)
    bool color_bytes = false;         // uchar colours, else float
    // Pose 0's face section, [faces_at, size): compared again as each keyframe is read.
    std::shared_ptr<const char[]> faces;
    size_t faces_size = 0;

    static std::optional<VertexDecoder> make(const PlyLayout& layout, bool colors) {
        if (!layout.little_endian || std::endian::native != std::endian::little ||
            layout.vertex_count == 0)
            return std::nullopt;
        VertexDecoder d;
        d.layout = layout;
        bool seen_xyz[3] = {}, seen_color[4] = {};
        const char* xyz_names[3] = {"x", "y", "z"};
        const char* color_names[4][2] = {{"red", "diffuse_red"},
                                         {"green", "diffuse_green"},
                                         {"blue", "diffuse_blue"},
                                         {"alpha", "diffuse_alpha"}};
        std::optional<ply::Type> color_type;
        for (const PlyLayout::Field& f : layout.vertex_fields) {
            for (int c = 0; c < 3; ++c)
                if (f.name == xyz_names[c] && !seen_xyz[c]) {
                    if (f.type != ply::Type::f32) return std::nullopt;
                    seen_xyz[c] = true;
                    d.xyz[c] = f.offset;
                }
            for (int c = 0; c < 4; ++c)
                if ((f.name == color_names[c][0] || f.name == color_names[c][1]) &&
                    !seen_color[c]) {
                    seen_color[c] = true;
                    if (!colors) continue;
                    if (color_type && f.type != *color_type) return std::nullopt;
                    color_type = f.type;
                    d.color[c] = int(f.offset);
                }
        }
        if (!seen_xyz[0] || !seen_xyz[1] || !seen_xyz[2]) return std::nullopt;
        if (colors) {
            if (d.color[0] < 0 || d.color[1] < 0 || d.color[2] < 0) return std::nullopt;
            if (color_type == ply::Type::u8)
                d.color_bytes = true;
            else if (color_type != ply::Type::f32)
                return std::nullopt;
        }
        return d;
    }

    // Keyframe `path` into positions (3 m) and colours (4 m, or empty), or false when its
    // header, size or face bytes are not pose 0's, or a value is not finite (read_mesh then
    // reads it and says why).
    bool read(const std::string& path, float* positions, float* colors,
              const std::optional<FileStamp>& checked) const {
        Fd file(path);
        std::optional<PlyLayout> l = binary_ply_layout(file);
        if (!l || l->header != layout.header || l->size != layout.size) return false;
        const size_t stride = size_t(layout.vertex_stride);
        const size_t per_chunk = std::max<size_t>(1, (size_t(1) << 22) / stride);
        char* chunk = scratch(per_chunk * stride);
        for (uint64_t v0 = 0; v0 < layout.vertex_count; v0 += per_chunk) {
            const size_t n = size_t(std::min<uint64_t>(per_chunk, layout.vertex_count - v0));
            if (!read_at(file.fd, chunk, n * stride, layout.vertices_at + v0 * stride))
                return false;
            for (size_t i = 0; i < n; ++i) {
                const char* record = chunk + i * stride;
                float* p = positions + 3 * (v0 + i);
                for (int c = 0; c < 3; ++c) {
                    std::memcpy(&p[c], record + xyz[c], 4);
                    if (!std::isfinite(p[c])) return false;
                }
                if (!colors) continue;
                float* q = colors + 4 * (v0 + i);
                for (int c = 0; c < 4; ++c) {
                    if (color[c] < 0) {
                        q[c] = 1.0f;
                    } else if (color_bytes) {
                        q[c] = float(double(uint8_t(record[color[c]])) / 255.0);
                    } else {
                        float f;
                        std::memcpy(&f, record + color[c], 4);
                        if (!std::isfinite(f)) return false;
                        q[c] = float(std::fmin(1.0, std::fmax(0.0, double(f))));
                    }
                }
            }
        }
        // The faces, pose 0's still, unless the file is as it was checked (and nothing wrote
        // to it while it was read here: else read_mesh reads it again).
        if (file.unchanged_since(checked)) return file.stamp_if_unchanged().has_value();
        return same_bytes_at(file.fd, layout.faces_at, faces.get(), faces_size);
    }
};

// Pose 0's faces, texture coordinates and materials (no positions): what a keyframe read
// whole is compared with.
Mesh topology_of(const Mesh& mesh) {
    Mesh t;
    t.face_offsets = mesh.face_offsets;
    t.face_indices = mesh.face_indices;
    t.uvs = mesh.uvs;
    t.corner_uvs = mesh.corner_uvs;
    t.materials = mesh.materials;
    t.face_materials = mesh.face_materials;
    return t;
}

// Reads keyframe k from its file when the window asks, extended by the vertices
// split_corner_uvs added. A binary PLY with pose 0's header and size (checked before the
// first frame by its face and texture coordinate bytes) has only its vertex records read and
// its face bytes compared with pose 0's again, and a text pose with pose 0's header and
// tail length (checked by its text) only the values through x y z (and colours) of its
// vertex lines, and its tail compared again: a file rewritten since the check with other
// faces is caught, its texture coordinates (pose 0's in every output) are not looked at
// again. Any other file is read whole and compared with pose 0 again: with pose 0's
// topology as the load kept it when some keyframe is read that way from the start (no
// decoder, or a pose whose bytes differ), else with pose 0's file read again the first time
// one is (a keyframe file that changed since the load), so that a bake of poses from one
// exporter holds pose 0's faces once as parsed and once as the file's bytes.
class FileKeySource final : public KeySource {
public:
    FileKeySource(std::vector<std::string> paths, std::optional<Mesh> first, size_t vertices,
                  std::vector<uint32_t> split_sources, bool blend_colors,
                  std::optional<VertexDecoder> decoder, std::optional<TextDecoder> text_decoder,
                  std::vector<std::optional<FileStamp>> stamps)
        : paths_(std::move(paths)),
          first_(std::move(first)),
          vertices_(vertices),
          split_sources_(std::move(split_sources)),
          blend_colors_(blend_colors),
          decoder_(std::move(decoder)),
          text_decoder_(std::move(text_decoder)),
          stamps_(std::move(stamps)) {}

    void read(size_t k, std::span<float> positions, std::span<float> colors) const override {
        const size_t m = vertices_, added = split_sources_.size();
        if (positions.size() != 3 * (m + added) ||
            colors.size() != (blend_colors_ ? 4 * (m + added) : 0))
            throw std::logic_error("FileKeySource: arrays of another size");
        if (decoder_ && decoder_->read(paths_.at(k), positions.data(),
                                       blend_colors_ ? colors.data() : nullptr, stamps_.at(k))) {
            append_split(positions, 3, m);
            if (blend_colors_) append_split(colors, 4, m);
            return;
        }
        if (text_decoder_ &&
            text_decoder_->read(paths_.at(k), positions.data(),
                                blend_colors_ ? colors.data() : nullptr, stamps_.at(k))) {
            append_split(positions, 3, m);
            if (blend_colors_) append_split(colors, 4, m);
            return;
        }
        Mesh mesh = read_mesh(paths_.at(k));
        resolve_textures(mesh, paths_[k], false);
        check_same_topology(first(), vertices_, paths_[0], mesh, paths_[k]);
        copy(mesh.positions, 3, positions);
        if (!blend_colors_) return;
        if (!mesh.has_colors())
            throw InputError(paths_[k] + ": no vertex colours any more (the file changed while " +
                             "it was baked)");
        copy(mesh.colors, 4, colors);
    }

private:
    const Mesh& first() const {
        std::call_once(first_read_, [this] {
            if (first_) return;
            Mesh mesh = read_mesh(paths_[0]);
            resolve_textures(mesh, paths_[0], false);
            // Pose 0's file must still be the one loaded (a whole sequence re-exported with
            // other faces would otherwise compare equal to itself): its decoder, which holds
            // the faces as loaded, says so.
            const size_t m = vertices_;
            std::vector<float> p(3 * m), c(blend_colors_ ? 4 * m : 0);
            float* colors = blend_colors_ ? c.data() : nullptr;
            const bool same = decoder_ ? decoder_->read(paths_[0], p.data(), colors, {})
                                       : text_decoder_->read(paths_[0], p.data(), colors, {});
            if (!same)
                throw InputError(paths_[0] + ": changed since the bake began (not the file " +
                                 "its faces were loaded from); bake again");
            first_ = topology_of(mesh);
        });
        return *first_;
    }

    // The split vertices copy their originals (the first m of `to`, n floats each).
    void append_split(std::span<float> to, size_t n, size_t m) const {
        float* added = to.data() + n * m;
        for (uint32_t v : split_sources_)
            for (size_t c = 0; c < n; ++c) *added++ = to[n * v + c];
    }

    void copy(const std::vector<float>& from, size_t n, std::span<float> to) const {
        if (to.size() != from.size() + n * split_sources_.size())
            throw std::logic_error("FileKeySource: arrays of another size");
        std::copy(from.begin(), from.end(), to.begin());
        float* added = to.data() + from.size();
        for (uint32_t v : split_sources_)
            for (size_t c = 0; c < n; ++c) *added++ = from[n * v + c];
    }

    std::vector<std::string> paths_;
    mutable std::optional<Mesh> first_;  // topology_of(pose 0), as read
    mutable std::once_flag first_read_;
    size_t vertices_;
    std::vector<uint32_t> split_sources_;
    bool blend_colors_;
    std::optional<VertexDecoder> decoder_;
    std::optional<TextDecoder> text_decoder_;
    std::vector<std::optional<FileStamp>> stamps_;  // of the poses checked by their bytes
};

// The check of the poses the bake does not read, while it runs: each compared with pose 0's
// bytes (`same`: same_ascii_pose for a text pose 0, same_face_bytes for a binary PLY) on a
// thread started here and, once settle() is called, on the load's pool too. The first pose
// whose bytes differ ends it: the run is done again with every pose checked first, which
// says what differs (or that nothing does).
class PoseLaterCheck final : public LaterCheck {
public:
    PoseLaterCheck(std::vector<std::string> paths, std::function<bool(const std::string&)> same,
                   ThreadPool& pool)
        : paths_(std::move(paths)),
          same_(std::move(same)),
          pool_(pool),
          thread_([this] { work(); }) {}
    ~PoseLaterCheck() override {
        abandon();
        thread_.join();
    }

    bool done() const override {
        std::lock_guard<std::mutex> lock(mutex_);
        return settled();
    }
    bool wait(const std::atomic<int>* cancel) const override {
        std::unique_lock<std::mutex> lock(mutex_);
        while (!settled()) {
            if (cancel && cancel->load()) return false;
            changed_.wait_for(lock, std::chrono::milliseconds(10));
        }
        return !differs_ && !stopped_;
    }
    bool settle(const std::atomic<int>* cancel) override {
        pool_.run(size_t(pool_.thread_count()), [this, cancel](size_t) { work(cancel); });
        return wait(cancel);
    }
    void abandon() override {
        std::lock_guard<std::mutex> lock(mutex_);
        stopped_ = true;
        changed_.notify_all();
    }

private:
    bool settled() const {
        return (next_ == paths_.size() || differs_ || stopped_) && running_ == 0;
    }
    void work(const std::atomic<int>* cancel = nullptr) {
        std::unique_lock<std::mutex> lock(mutex_);
        while (next_ < paths_.size() && !differs_ && !stopped_) {
            if (cancel && cancel->load()) {
                stopped_ = true;
                changed_.notify_all();
                break;
            }
            const std::string& path = paths_[next_++];
            ++running_;
            lock.unlock();
            bool same = false;
            try {
                same = same_(path);
            } catch (...) {
            }
            lock.lock();
            --running_;
            differs_ = differs_ || !same;
            changed_.notify_all();
        }
    }

    const std::vector<std::string> paths_;
    // The comparison, holding what the poses are compared with (pose 0's layout, texture
    // coordinates and tail or faces; its file is let go by the load meanwhile).
    const std::function<bool(const std::string&)> same_;
    ThreadPool& pool_;
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    size_t next_ = 0, running_ = 0;
    bool differs_ = false, stopped_ = false;
    std::thread thread_;  // last: started once the rest is set
};

}  // namespace

namespace {

PoseSet load_streamed(const std::vector<std::string>& paths, ThreadPool& pool,
                      std::vector<std::string>& warnings, const std::vector<bool>& unread,
                      bool defer);

}  // namespace

PoseSet load_poses_streamed(const std::vector<std::string>& paths, ThreadPool& pool,
                            std::vector<std::string>& warnings) {
    return load_streamed(paths, pool, warnings, {}, false);
}

PoseSet load_slice_poses(const std::vector<std::string>& paths, ThreadPool& pool,
                         std::vector<std::string>& warnings, const std::vector<bool>& unread,
                         bool defer) {
    if (std::find(unread.begin(), unread.end(), true) == unread.end())
        return load_streamed(paths, pool, warnings, {}, false);
    const size_t warned = warnings.size();
    try {
        return load_streamed(paths, pool, warnings, unread, defer);
    } catch (...) {
        // A pose differs: one checked later, or whose values do not read, may come first in
        // order, and the error is the first one's, as for a whole run. Every pose checked
        // now and whole, then.
        warnings.resize(warned);
        return load_streamed(paths, pool, warnings, {}, false);
    }
}

namespace {

PoseSet load_streamed(const std::vector<std::string>& paths, ThreadPool& pool,
                      std::vector<std::string>& warnings, const std::vector<bool>& unread,
                      bool defer) {
    if (paths.empty()) throw InputError("no poses");
    const size_t p = paths.size();
    // Pose 0 read whole (a PLY or an OFF), then on the pool: pose 0 parsed from those bytes
    // (task 0) while every other pose is compared with it, one file per thread: a binary
    // PLY's face bytes and texture coordinate fields with pose 0's in its file, a text
    // pose's lines with pose 0's lines.
    std::optional<WholeFile> first_file;
    if (own_format(paths[0])) first_file = read_whole(paths[0]);
    std::optional<FaceBytes> first_faces;  // a binary PLY's, which then holds the file
    if (lower_extension(paths[0]) == ".ply") first_faces = face_bytes_of(first_file);
    std::shared_ptr<AsciiFirst> first_ascii;  // or pose 0's ASCII PLY or OFF lines
    const auto never_read = [&](size_t k) { return k < unread.size() && unread[k]; };
    // A text pose 0's lines are taken on the pool while it is parsed there too (first_file
    // kept for both), unless a check of the poses never read is to run while the bake does:
    // that starts with pose 0's lines known, and holds the file.
    std::once_flag first_lines;
    bool later = false;
    for (size_t k = 1; k < p && defer; ++k) later = later || never_read(k);
    if (first_file && later)
        if (std::optional<AsciiFirst> a = ascii_first_of(paths[0], *first_file)) {
            a->file = std::move(first_file);
            first_file.reset();  // a moved-from optional still holds a (moved-from) file
            first_ascii = std::make_shared<AsciiFirst>(std::move(*a));
        }
    // Pose 0's lines from first_file, by the first thread that needs them (the others wait).
    auto take_first_lines = [&] {
        std::call_once(first_lines, [&] {
            if (!first_file) return;
            if (std::optional<AsciiFirst> a = ascii_first_of(paths[0], *first_file))
                first_ascii = std::make_shared<AsciiFirst>(std::move(*a));
        });
    };
    Mesh mesh;
    std::exception_ptr first_error;
    std::vector<char> same_bytes(p, 0);
    std::vector<std::optional<FileStamp>> stamps(p);  // of the poses as they were checked
    // What is kept of a binary pose 0 past this pass (its texture coordinates too when a
    // check runs while the bake does).
    std::shared_ptr<const BinaryFirst> first_binary;
    if (first_faces) first_binary = BinaryFirst::of(*first_faces, later);
    // The poses the bake does not read, beside pose 0's folder (materials resolve there):
    // checked while it runs, the others now.
    const auto folder = [](const std::string& path) {
        return std::filesystem::path(path).parent_path();
    };
    // (A binary pose of another size than pose 0 cannot match its bytes: checked now.) Decided
    // once per pose: a pose is either checked later or now.
    std::vector<char> deferred(p, 0);
    for (size_t k = 1; k < p; ++k) {
        std::error_code ec;
        deferred[k] = defer && (first_ascii || first_binary) && never_read(k) &&
                      folder(paths[k]) == folder(paths[0]) &&
                      (!first_binary ||
                       std::filesystem::file_size(paths[k], ec) == first_binary->layout.size);
    }
    std::vector<std::string> later_paths;
    for (size_t k = 1; k < p; ++k)
        if (deferred[k]) later_paths.push_back(paths[k]);
    const size_t checked_later = later_paths.size();
    std::shared_ptr<PoseLaterCheck> later_check;
    if (!later_paths.empty()) {
        std::function<bool(const std::string&)> same;
        if (first_ascii)
            same = [first =
                        std::shared_ptr<const AsciiFirst>(first_ascii)](const std::string& path) {
                std::optional<FileStamp> stamp;
                return same_ascii_pose(path, *first, stamp, Check::tokens);
            };
        else
            same = [first = first_binary, uvs = first_binary->uvs()](const std::string& path) {
                std::optional<FileStamp> stamp;
                return same_face_bytes(path, first->layout, first->faces.get(), first->faces_size,
                                       uvs, stamp);
            };
        try {
            later_check =
                std::make_shared<PoseLaterCheck>(std::move(later_paths), std::move(same), pool);
        } catch (const std::system_error&) {  // no thread to be had: checked now
        }
    }
    std::vector<size_t> now = {0};
    for (size_t k = 1; k < p; ++k)
        if (later_check && deferred[k])
            same_bytes[k] = 1;  // as pose 0, until its check says otherwise
        else
            now.push_back(k);
    const UvRecords first_uvs = first_faces ? first_faces->uvs() : UvRecords{};
    // Task 0 parses pose 0 (from the bytes its lines were taken from, as read_mesh would);
    // the others compare a pose with it, the first of them taking pose 0's lines first.
    pool.run(now.size(), [&](size_t i) {
        const size_t k = now[i];
        try {
            if (k == 0) {
                if (first_faces)
                    mesh = parse_ply(first_faces->file.text.data(), first_faces->file.text.size(),
                                     paths[0]);
                else if (first_file)
                    mesh =
                        lower_extension(paths[0]) == ".ply"
                            ? parse_ply(first_file->text.data(), first_file->text.size(), paths[0])
                            : parse_off(first_file->text.data(), first_file->text.size(), paths[0]);
                else
                    mesh = first_ascii ? first_ascii->parse() : read_mesh(paths[0]);
                return;
            }
            take_first_lines();
            same_bytes[k] =
                (first_faces && same_face_bytes(paths[k], first_faces->layout, first_faces->faces,
                                                first_faces->size, first_uvs, stamps[k])) ||
                (first_ascii && same_ascii_pose(paths[k], *first_ascii, stamps[k],
                                                never_read(k) ? Check::tokens : Check::values));
        } catch (...) {
            if (k == 0) first_error = std::current_exception();  // else: read whole below
        }
    });
    // Of pose 0's binary file, only first_binary is kept from here.
    first_file.reset();
    first_faces.reset();
    if (first_error) std::rethrow_exception(first_error);
    if (mesh.vertex_count() == 0) throw InputError(paths[0] + ": no vertices (nothing to bake)");
    // Texture files resolve against each pose's folder: a pose elsewhere is compared whole.
    if (!mesh.materials.empty())
        for (size_t k = 1; k < p; ++k)
            if (folder(paths[k]) != folder(paths[0])) same_bytes[k] = 0;
    resolve_textures(mesh, paths[0], true);
    const size_t m = mesh.vertex_count();
    const bool first_colors = mesh.has_colors();

    // The poses whose bytes differ from pose 0's, one file per thread: read whole and compared.
    std::vector<size_t> whole;
    for (size_t k = 1; k < p; ++k)
        if (!same_bytes[k]) whole.push_back(k), stamps[k].reset();
    std::vector<char> has_colors(p, first_colors);
    std::vector<std::exception_ptr> errors(p);
    // What the reader said of each pose read whole; a pose checked by its bytes has pose 0's
    // header, whose warnings stand for it.
    std::vector<std::vector<std::string>> read_warnings(p);
    read_warnings[0] = std::move(mesh.warnings);
    pool.run(whole.size(), [&](size_t i) {
        const size_t k = whole[i];
        try {
            Mesh other = read_mesh(paths[k]);
            resolve_textures(other, paths[k], false);
            check_same_topology(mesh, m, paths[0], other, paths[k]);
            has_colors[k] = other.has_colors();
            read_warnings[k] = std::move(other.warnings);
        } catch (...) {
            errors[k] = std::current_exception();
        }
    });
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);

    // The readers' warnings pose by pose, and the ones load_poses gives when colours do not
    // blend (they blend when every pose has them).
    bool all_colors = first_colors;
    for (std::string& w : read_warnings[0]) warnings.push_back(std::move(w));
    for (size_t k = 1; k < p; ++k) {
        for (std::string& w : read_warnings[k]) warnings.push_back(std::move(w));
        if (all_colors && !has_colors[k]) {
            all_colors = false;
            warnings.push_back(paths[k] + ": no vertex colours; using " + paths[0] +
                               "'s colours for every frame");
        } else if (!first_colors && has_colors[k]) {
            warnings.push_back(paths[k] + ": vertex colours ignored (" + paths[0] + " has none)");
        }
    }

    const bool colors_blend = all_colors && p > 1;
    std::optional<VertexDecoder> decoder;
    if (first_binary) decoder = VertexDecoder::make(first_binary->layout, colors_blend);
    if (decoder) {  // pose 0's faces, which the keyframes' are compared with again as read
        decoder->faces = first_binary->faces;
        decoder->faces_size = first_binary->faces_size;
    }
    first_binary.reset();
    std::optional<TextDecoder> text_decoder;
    if (first_ascii) {
        // Pose 0's texture coordinate text, unless the check still running needs it.
        if (!later_check) std::string().swap(first_ascii->uvs);
        text_decoder = TextDecoder::make(first_ascii, colors_blend);
    }
    first_ascii.reset();
    std::optional<Mesh> first;  // kept when keyframes are read whole from the start
    if ((!decoder && !text_decoder) || !whole.empty()) first = topology_of(mesh);

    PoseSet set;
    add_pose(set, std::move(mesh), paths[0]);
    split_corner_uvs(set);
    set.names = paths;
    set.streamed_keys = p;
    set.streamed_checked_whole = whole.size();
    set.streamed_colors_blend = colors_blend;
    set.later_check = std::move(later_check);
    set.streamed_checked_later = set.later_check ? checked_later : 0;
    set.source = std::make_shared<FileKeySource>(paths, std::move(first), m, set.split_sources,
                                                 set.streamed_colors_blend, std::move(decoder),
                                                 std::move(text_decoder), std::move(stamps));
    return set;
}

}  // namespace

}  // namespace kb

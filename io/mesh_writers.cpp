#include "io/mesh_writers.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/paths.h"

static_assert(std::endian::native == std::endian::little, "writers assume a little-endian host");

namespace kb {

std::optional<MeshFormat> mesh_format_for(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".ply") return MeshFormat::ply;
    if (ext == ".off") return MeshFormat::off;
    if (ext == ".obj") return MeshFormat::obj;
    return std::nullopt;
}

std::string pc2_rest_mesh_path(const std::string& pc2_path) {
    return std::filesystem::path(pc2_path).replace_extension(".ply").string();
}

namespace {

uint8_t to_byte(float c) {
    return uint8_t(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

void append_float(std::string& s, float v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest exact round trip
    s.append(buf, r.ptr);
}

void append_uint(std::string& s, uint64_t v) {
    char buf[24];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
}

size_t max_face_size(const PoseSet& poses) {
    size_t n = 0;
    for (size_t f = 0; f < poses.face_count(); ++f)
        n = std::max<size_t>(n, poses.face_offsets[f + 1] - poses.face_offsets[f]);
    return n;
}

// The texture as a file in `dir` names it: relative ("../tex/skin.png", '/' separated), or
// absolute when no relative path leads there.
std::string texture_reference(const std::string& texture, const std::string& dir) {
    std::error_code ec;
    std::filesystem::path abs = std::filesystem::absolute(texture, ec);
    std::filesystem::path base = std::filesystem::absolute(dir.empty() ? "." : dir, ec);
    std::filesystem::path rel = abs.lexically_normal().lexically_relative(base.lexically_normal());
    return (rel.empty() ? abs : rel).generic_string();
}

// With several materials: each one's texture as a file in `dir` names it ("" for none, and
// for every one without texture coordinates); empty with one material.
std::vector<std::string> material_textures(const PoseSet& poses, const std::string& dir) {
    std::vector<std::string> out;
    for (const Material& m : poses.materials)
        out.push_back(poses.has_uvs() && !m.texture.empty() ? texture_reference(m.texture, dir)
                                                            : std::string());
    return out;
}

// The MTL of OBJ frames with several materials: each one's Kd, d (below 1) and map_Kd.
std::string materials_mtl(const PoseSet& poses, const std::vector<std::string>& textures) {
    std::string out = "# keybake: the materials of the OBJ frames\n";
    for (size_t i = 0; i < poses.materials.size(); ++i) {
        const Material& m = poses.materials[i];
        out += "newmtl " + m.name + "\nKd";
        for (int c = 0; c < 3; ++c) {
            out += ' ';
            append_float(out, m.base_color.empty() ? 1.0f : m.base_color[size_t(c)]);
        }
        out += '\n';
        if (!m.base_color.empty() && m.base_color[3] < 1.0f) {
            out += "d ";
            append_float(out, m.base_color[3]);
            out += '\n';
        }
        if (!textures[i].empty()) out += "map_Kd " + textures[i] + "\n";
    }
    return out;
}

// Encodes one mesh in one format. The face block, identical in every frame, is built once.
// Texture coordinates (static, like the faces) are written when the poses have them: PLY
// "s t" (with "comment TextureFile" naming `texture`), OFF's ST prefix, OBJ "vt" with
// "f v/vt" corners (and "mtllib" of `mtl` when it is set).
//
// Several materials (poses.materials): OBJ "usemtl NAME" before each run of faces of one
// material (the MTL `mtl` has them all); PLY, when every material has a texture
// (`material_textures`, as the files name them) and there are two or more distinct ones, one
// "comment TextureFile" per distinct texture and "property int texnumber" per face. OFF
// carries neither.
class MeshEncoder {
public:
    MeshEncoder(const PoseSet& poses, MeshFormat format, bool ascii, std::string texture = {},
                std::string mtl = {}, std::vector<std::string> material_textures = {})
        : poses_(poses),
          format_(format),
          ascii_(ascii || format != MeshFormat::ply),
          texture_(std::move(texture)),
          mtl_(std::move(mtl)) {
        if (format_ == MeshFormat::ply) choose_texnumbers(material_textures);
        build_face_block();
    }

    void write(AtomicFile& file, const float* positions, const float* colors) {
        const size_t m = poses_.vertex_count();
        text_.clear();  // appended to, never assigned: its buffer serves every frame
        switch (format_) {
            case MeshFormat::ply:
                text_ += ply_header(colors != nullptr);
                break;
            case MeshFormat::off:
                text_ += poses_.has_uvs() ? "ST" : "";
                text_ += colors ? "COFF\n" : "OFF\n";
                append_uint(text_, m);
                text_ += ' ';
                append_uint(text_, poses_.face_count());
                text_ += " 0\n";
                break;
            case MeshFormat::obj:
                text_ += "# keybake frame\n";
                if (!mtl_.empty()) text_ += "mtllib " + mtl_ + "\n";
                break;
        }
        if (!ascii_) {
            file.write(text_);
            write_binary_vertices(file, positions, colors);
        } else {
            // Text vertices in slices so the buffer stays small for big meshes.
            for (size_t v = 0; v < m; ++v) {
                if (format_ == MeshFormat::obj) text_ += "v ";
                for (int c = 0; c < 3; ++c) {
                    if (c) text_ += ' ';
                    append_float(text_, positions[3 * v + c]);
                }
                if (format_ == MeshFormat::ply) append_uv(v);  // x y z s t [rgba]
                if (colors) append_color(v, colors);
                if (format_ == MeshFormat::off) append_uv(v);  // Geomview: x y z [rgba] s t
                text_ += '\n';
                if (text_.size() > (size_t(1) << 20)) file.write(text_), text_.clear();
            }
            file.write(text_);
        }
        if (format_ == MeshFormat::obj) file.write(obj_uvs_);
        file.write(faces_);
    }

private:
    // PLY: the distinct textures of the materials, when every material has one and there are
    // two or more, and each material's index among them (its faces' texnumber).
    void choose_texnumbers(const std::vector<std::string>& material_textures) {
        if (!poses_.has_materials() || !poses_.has_uvs() ||
            material_textures.size() != poses_.materials.size())
            return;
        std::vector<std::string> distinct;
        std::vector<uint32_t> index;
        for (const std::string& t : material_textures) {
            if (t.empty()) return;
            auto it = std::find(distinct.begin(), distinct.end(), t);
            index.push_back(uint32_t(it - distinct.begin()));
            if (it == distinct.end()) distinct.push_back(t);
        }
        if (distinct.size() < 2) return;
        ply_textures_ = std::move(distinct);
        texnumber_ = std::move(index);
    }

    void append_uv(size_t v) {
        if (!poses_.has_uvs()) return;
        for (int c = 0; c < 2; ++c) {
            text_ += ' ';
            append_float(text_, poses_.uvs[2 * v + c]);
        }
    }

    void append_color(size_t v, const float* colors) {
        for (int c = 0; c < (format_ == MeshFormat::obj ? 3 : 4); ++c) {
            text_ += ' ';
            if (format_ == MeshFormat::obj)
                append_float(text_, std::clamp(colors[4 * v + c], 0.0f, 1.0f));
            else
                append_uint(text_, to_byte(colors[4 * v + c]));
        }
    }

    std::string ply_header(bool colors) const {
        std::string h = "ply\nformat ";
        h += ascii_ ? "ascii" : "binary_little_endian";
        h += " 1.0\ncomment written by keybake " KEYBAKE_VERSION "\n";
        if (!ply_textures_.empty()) {
            for (const std::string& t : ply_textures_) h += "comment TextureFile " + t + "\n";
        } else if (poses_.has_uvs() && !texture_.empty()) {
            h += "comment TextureFile " + texture_ + "\n";
        }
        h += "element vertex ";
        append_uint(h, poses_.vertex_count());
        h += "\nproperty float x\nproperty float y\nproperty float z\n";
        if (poses_.has_uvs()) h += "property float s\nproperty float t\n";
        if (colors)
            h += "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                 "property uchar alpha\n";
        h += "element face ";
        append_uint(h, poses_.face_count());
        h += big_faces_ ? "\nproperty list uint uint vertex_indices\n"
                        : "\nproperty list uchar uint vertex_indices\n";
        if (!texnumber_.empty()) h += "property int texnumber\n";
        h += "end_header\n";
        return h;
    }

    void write_binary_vertices(AtomicFile& file, const float* positions, const float* colors) {
        const size_t m = poses_.vertex_count();
        const bool uvs = poses_.has_uvs();
        if (!colors && !uvs) {
            file.write(positions, m * 12);  // float xyz as they are in memory
            return;
        }
        const size_t record = 12 + (uvs ? 8 : 0) + (colors ? 4 : 0);  // xyz [st] [rgba]
        constexpr size_t kSlice = 1 << 16;
        std::string& buf = text_;
        for (size_t v0 = 0; v0 < m; v0 += kSlice) {
            size_t v1 = std::min(m, v0 + kSlice);
            buf.resize((v1 - v0) * record);
            char* p = buf.data();
            for (size_t v = v0; v < v1; ++v, p += record) {
                std::memcpy(p, positions + 3 * v, 12);
                if (uvs) std::memcpy(p + 12, poses_.uvs.data() + 2 * v, 8);
                if (colors)
                    for (int c = 0; c < 4; ++c)
                        p[record - 4 + c] = char(to_byte(colors[4 * v + c]));
            }
            file.write(buf);
        }
    }

    void build_face_block() {
        const size_t faces = poses_.face_count();
        big_faces_ = max_face_size(poses_) > 255;
        const bool usemtl = format_ == MeshFormat::obj && poses_.has_materials() && !mtl_.empty();
        for (size_t f = 0; f < faces; ++f) {
            uint32_t a = poses_.face_offsets[f], b = poses_.face_offsets[f + 1];
            const int32_t texnumber =
                texnumber_.empty() ? 0 : int32_t(texnumber_[poses_.face_materials[f]]);
            if (!ascii_) {
                uint32_t n = b - a;
                if (big_faces_)
                    faces_.append(reinterpret_cast<const char*>(&n), 4);
                else
                    faces_.push_back(char(uint8_t(n)));
                faces_.append(reinterpret_cast<const char*>(&poses_.face_indices[a]),
                              size_t(n) * 4);
                if (!texnumber_.empty())
                    faces_.append(reinterpret_cast<const char*>(&texnumber), 4);
                continue;
            }
            if (usemtl && (f == 0 || poses_.face_materials[f] != poses_.face_materials[f - 1]))
                faces_ += "usemtl " + poses_.materials[poses_.face_materials[f]].name + "\n";
            if (format_ == MeshFormat::obj) {
                faces_ += 'f';
            } else {
                append_uint(faces_, b - a);
            }
            const bool corners = format_ == MeshFormat::obj && poses_.has_uvs();
            for (uint32_t i = a; i < b; ++i) {
                faces_ += ' ';
                uint32_t v = poses_.face_indices[i] + (format_ == MeshFormat::obj ? 1 : 0);
                append_uint(faces_, v);
                if (corners) {  // f v/vt: the UVs are per vertex, so vt index = v index
                    faces_ += '/';
                    append_uint(faces_, v);
                }
            }
            if (!texnumber_.empty()) {
                faces_ += ' ';
                append_uint(faces_, uint32_t(texnumber));
            }
            faces_ += '\n';
        }
        if (format_ == MeshFormat::obj && poses_.has_uvs()) {
            for (size_t v = 0; v < poses_.vertex_count(); ++v) {
                obj_uvs_ += "vt ";
                append_float(obj_uvs_, poses_.uvs[2 * v]);
                obj_uvs_ += ' ';
                append_float(obj_uvs_, poses_.uvs[2 * v + 1]);
                obj_uvs_ += '\n';
            }
            if (!mtl_.empty() && !poses_.has_materials()) obj_uvs_ += "usemtl keybake\n";
        }
    }

    const PoseSet& poses_;
    MeshFormat format_;
    bool ascii_;
    std::string texture_, mtl_;              // as the written files name them
    std::vector<std::string> ply_textures_;  // PLY with several: the TextureFile comments
    std::vector<uint32_t> texnumber_;        // and each material's index among them
    bool big_faces_ = false;
    std::string faces_;
    std::string obj_uvs_;  // OBJ: the vt lines (and usemtl), static like the faces
    std::string text_;
};

// Commits (fsync + rename) written frames on a fixed set of threads started once per run, so
// a run of any length starts kThreads threads, not one per frame. commit() returns when the
// job is queued; its future holds the commit's OutputError, if any.
class Committer {
public:
    static constexpr size_t kThreads = 4;

    Committer() {
        for (size_t i = 0; i < kThreads; ++i) threads_.emplace_back([this] { work(); });
    }
    ~Committer() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        ready_.notify_all();
        for (std::thread& t : threads_) t.join();  // queued jobs are finished first
    }
    Committer(const Committer&) = delete;
    Committer& operator=(const Committer&) = delete;

    // `before_rename`: as AtomicFile::commit's.
    std::shared_future<void> commit(AtomicFile* file, std::function<void()> before_rename) {
        std::promise<void> done;
        std::shared_future<void> future = done.get_future().share();
        {
            std::lock_guard<std::mutex> lock(mutex_);
            jobs_.push_back({file, std::move(before_rename), std::move(done)});
        }
        ready_.notify_one();
        return future;
    }

private:
    struct Job {
        AtomicFile* file = nullptr;
        std::function<void()> before_rename;
        std::promise<void> done;
    };

    void work() {
        for (;;) {
            Job job;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                ready_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
                if (jobs_.empty()) return;
                job = std::move(jobs_.front());
                jobs_.pop_front();
            }
            try {
                job.file->commit(job.before_rename);
                job.done.set_value();
            } catch (...) {
                job.done.set_exception(std::current_exception());
            }
        }
    }

    std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<Job> jobs_;
    bool stop_ = false;
    std::vector<std::thread> threads_;
};

// A sink that holds its commits while the poses' later check runs (PoseSet::later_check):
// the folders of `path` that do not exist yet, which the file about to be made there makes,
// noted in `made` to be removed again (remove_made_folders) when the check fails.
void note_missing_folders(const std::string& path, std::vector<std::filesystem::path>& made) {
    std::error_code ec;
    for (std::filesystem::path d = std::filesystem::path(path).parent_path();
         !d.empty() && d != d.parent_path() && !std::filesystem::exists(d, ec); d = d.parent_path())
        made.push_back(d);
}

// The folders noted, deepest first, each removed when empty (its files, temporaries, gone
// first).
void remove_made_folders(std::vector<std::filesystem::path>& made) {
    std::sort(made.begin(), made.end(),
              [](const auto& a, const auto& b) { return a.native().size() > b.native().size(); });
    std::error_code ec;
    for (const std::filesystem::path& d : made) std::filesystem::remove(d, ec);
    made.clear();
}

// Waits for the poses' later check, helping it (LaterCheck::settle): throws Cancelled when
// the run is stopped meanwhile, LaterCheckFailed when the check fails.
void settle_later(LaterCheck& later, const std::atomic<int>* cancel) {
    if (later.settle(cancel)) return;
    if (cancel && cancel->load()) throw Cancelled{cancel->load()};
    throw LaterCheckFailed();
}

class FrameMeshWriter final : public FrameSink {
public:
    FrameMeshWriter(std::optional<FramePattern> pattern, std::string path, MeshFormat format,
                    bool ascii)
        : pattern_(std::move(pattern)), path_(std::move(path)), format_(format), ascii_(ascii) {}

    void begin(const BakeContext& context) override {
        const PoseSet& poses = context.poses;
        later_ = poses.later_check;
        cancel_ = context.cancel;
        const std::string first = pattern_ ? pattern_->format(context.range.first) : path_;
        const std::string dir = std::filesystem::path(first).parent_path().string();
        std::string texture, mtl;
        if (poses.has_uvs() && !poses.texture.empty())
            texture = texture_reference(poses.texture, dir);
        std::vector<std::string> textures = material_textures(poses, dir);
        if (format_ == MeshFormat::obj && poses.has_materials())
            mtl = write_mtl(dir, materials_mtl(poses, textures));
        else if (format_ == MeshFormat::obj && !texture.empty())
            mtl = write_mtl(dir,
                            "# keybake: the material of the OBJ frames\nnewmtl keybake\n"
                            "Kd 1 1 1\nmap_Kd " +
                                texture + "\n");
        encoder_ = std::make_unique<MeshEncoder>(poses, format_, ascii_, texture, mtl, textures);
        committer_ = std::make_unique<Committer>();
    }

    bool holds_commits() const override { return true; }

    ~FrameMeshWriter() override {
        for (Commit& c : committing_)
            if (c.done.valid()) c.done.wait();  // never unlink under a running fsync
        committer_.reset();
        // The folders made for frames held while the poses' check ran, when it failed (or the
        // run stopped): none of those frames was kept (their temporaries go first), so the
        // folders go too, when empty.
        if (!made_.empty() && !later_->wait()) {
            committing_.clear();
            remove_made_folders(made_);
        }
    }

    // The fsync + rename of a written frame runs on a commit thread while the next frames are
    // written: up to kInFlight frames wait on the disk at once, so its sync latency neither
    // stalls the writes nor serialises the syncs. The bytes are in the page cache already;
    // each frame in flight holds only a file descriptor. While the poses' later check runs,
    // up to kHeld frames wait for it, synced but not renamed.
    void write_frame(const Frame& frame) override {
        if (!pattern_ && frames_++ > 0)
            throw InputError(path_ + ": one file takes one frame (use a frame field, frame_%04d)");
        const std::string path = pattern_ ? pattern_->format(frame.index) : path_;
        if (later_ && later_->done()) {
            if (!later_->wait()) throw LaterCheckFailed();  // nothing to keep
            later_.reset(), made_.clear();  // passed: the frames from here on as without it
        }
        if (later_) note_missing_folders(path, made_);
        auto file = std::make_unique<AtomicFile>(path);
        encoder_->write(*file, frame.positions, frame.colors);
        file->flush_and_release();
        file->start_writeback();
        if (committing_.size() >= (later_ ? kHeld : kInFlight)) wait_for_oldest();
        AtomicFile* f = file.get();
        std::function<void()> checked;
        if (later_)
            checked = [later = later_, cancel = cancel_] {
                if (later->wait(cancel)) return;
                if (cancel && cancel->load()) throw Cancelled{cancel->load()};
                throw LaterCheckFailed();
            };
        committing_.push_back({std::move(file), committer_->commit(f, std::move(checked))});
    }

    // Frames are committed, and listed as outputs, in frame order.
    void finish() override {
        settle();
        while (!committing_.empty()) wait_for_oldest();
    }

    // Frames still committing are waited for and listed when they made it: they are
    // complete files (an interrupted bake reports them as kept).
    std::vector<std::string> outputs() const override {
        std::vector<std::string> out = outputs_;
        for (const Commit& c : committing_) {
            try {
                c.done.get();
                out.push_back(c.file->path());
            } catch (...) {
            }
        }
        return out;
    }

private:
    static constexpr size_t kInFlight = Committer::kThreads;
    static constexpr size_t kHeld = 64;

    // OBJ frames with a texture or several materials: one MTL (`text`) for the sequence,
    // beside the frames, named after the pattern's file name without its frame field
    // ("frames/frame_%04d.obj" -> "frames/frame.mtl"). Returns its name as the frames
    // reference it.
    std::string write_mtl(const std::string& dir, const std::string& text) {
        std::string stem = pattern_ ? std::filesystem::path(pattern_->prefix).filename().string()
                                    : std::filesystem::path(path_).stem().string();
        while (!stem.empty() && (stem.back() == '_' || stem.back() == '.' || stem.back() == '-'))
            stem.pop_back();
        if (stem.empty()) stem = "material";
        const std::string name = stem + ".mtl";
        settle();  // nothing is written before the poses' check has passed
        AtomicFile mtl((std::filesystem::path(dir) / name).string());
        mtl.write(text);
        mtl.commit();
        outputs_.push_back(mtl.path());
        return name;
    }

    // Waits for the poses' later check, if any, helping it (settle_later).
    void settle() {
        if (later_) settle_later(*later_, cancel_);
    }

    struct Commit {
        std::unique_ptr<AtomicFile> file;
        std::shared_future<void> done;
    };

    void wait_for_oldest() {
        Commit c = std::move(committing_.front());
        committing_.pop_front();
        try {
            c.done.get();  // rethrows the commit's OutputError
        } catch (...) {
            // The later frames in flight are complete files: keep and list those that made it.
            for (Commit& rest : committing_) {
                try {
                    rest.done.get();
                    outputs_.push_back(rest.file->path());
                } catch (...) {
                }
            }
            committing_.clear();
            throw;
        }
        outputs_.push_back(c.file->path());
    }

    std::optional<FramePattern> pattern_;  // none: the run's one frame goes to path_
    std::string path_;
    int64_t frames_ = 0;
    MeshFormat format_;
    bool ascii_;
    std::unique_ptr<MeshEncoder> encoder_;
    std::deque<Commit> committing_;  // written, being committed, oldest first
    std::unique_ptr<Committer> committer_;
    std::vector<std::string> outputs_;
    std::shared_ptr<LaterCheck> later_;  // the poses' check still running, or null
    const std::atomic<int>* cancel_ = nullptr;
    std::vector<std::filesystem::path> made_;  // folders made while it ran
};

class Pc2Writer final : public FrameSink {
public:
    explicit Pc2Writer(std::string path) : path_(std::move(path)) {}

    // Its two files are committed at the end, once the poses' later check has passed.
    bool holds_commits() const override { return true; }

    ~Pc2Writer() override {
        // The check failed (or the run stopped): the temporaries go, then the folders they made.
        if (!made_.empty() && !later_->wait()) {
            rest_.reset(), cache_.reset();
            remove_made_folders(made_);
        }
    }

    void begin(const BakeContext& context) override {
        const PoseSet& poses = context.poses;
        later_ = poses.later_check;
        cancel_ = context.cancel;
        if (later_) note_missing_folders(path_, made_);  // the rest mesh's folder too
        rest_ = std::make_unique<AtomicFile>(pc2_rest_mesh_path(path_));
        std::string texture;  // the rest mesh keeps the UVs and names the texture(s)
        const std::string dir = std::filesystem::path(rest_->path()).parent_path().string();
        if (poses.has_uvs() && !poses.texture.empty())
            texture = texture_reference(poses.texture, dir);
        MeshEncoder(poses, MeshFormat::ply, false, texture, {}, material_textures(poses, dir))
            .write(*rest_, poses.positions[0].data(),
                   poses.has_colors() ? poses.colors[0].data() : nullptr);
        cache_ = std::make_unique<AtomicFile>(path_);
        // Made durable every 4 MiB behind the bake, so the fsync at the end has little left.
        cache_->sync_every(size_t(4) << 20);
        char header[32] = "POINTCACHE2";  // 12 bytes with its NUL
        int32_t version = 1, points = int32_t(poses.vertex_count()),
                samples = int32_t(context.range.count());
        float start = float(context.range.first), rate = 1.0f;
        std::memcpy(header + 12, &version, 4);
        std::memcpy(header + 16, &points, 4);
        std::memcpy(header + 20, &start, 4);
        std::memcpy(header + 24, &rate, 4);
        std::memcpy(header + 28, &samples, 4);
        cache_->write(header, 32);
        vertices_ = poses.vertex_count();
    }

    void write_frame(const Frame& frame) override {
        // The poses' check failed already: the run is done again, without writing the rest.
        if (later_ && later_->done() && !later_->wait()) throw LaterCheckFailed();
        cache_->write(frame.positions, vertices_ * 12);
    }

    void finish() override {
        if (later_) settle_later(*later_, cancel_);
        rest_->commit();
        cache_->commit();
        outputs_ = {cache_->path(), rest_->path()};
    }

    std::vector<std::string> outputs() const override { return outputs_; }

private:
    std::string path_;
    std::unique_ptr<AtomicFile> rest_, cache_;
    size_t vertices_ = 0;
    std::vector<std::string> outputs_;
    std::shared_ptr<LaterCheck> later_;  // the poses' check still running, or null
    const std::atomic<int>* cancel_ = nullptr;
    std::vector<std::filesystem::path> made_;  // folders made while it ran
};

}  // namespace

std::unique_ptr<FrameSink> make_frame_mesh_writer(const std::optional<FramePattern>& pattern,
                                                  const std::string& path, MeshFormat format,
                                                  bool ascii) {
    return std::make_unique<FrameMeshWriter>(pattern, path, format, ascii);
}

std::unique_ptr<FrameSink> make_pc2_writer(const std::string& path) {
    return std::make_unique<Pc2Writer>(path);
}

}  // namespace kb

#include "io/inputs.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string_view>

#include "core/error.h"
#include "core/thread_pool.h"
#include "io/frame_pattern.h"
#include "io/mesh_reader.h"
#include "io/paths.h"

namespace fs = std::filesystem;

namespace kb {

bool natural_less(const std::string& a, const std::string& b) {
    size_t i = 0, j = 0;
    auto digit = [](char c) { return c >= '0' && c <= '9'; };
    while (i < a.size() && j < b.size()) {
        if (digit(a[i]) && digit(b[j])) {
            size_t i0 = i, j0 = j;
            while (i0 < a.size() && a[i0] == '0') ++i0;  // value: skip leading zeros
            while (j0 < b.size() && b[j0] == '0') ++j0;
            size_t i1 = i0, j1 = j0;
            while (i1 < a.size() && digit(a[i1])) ++i1;
            while (j1 < b.size() && digit(b[j1])) ++j1;
            if (i1 - i0 != j1 - j0) return i1 - i0 < j1 - j0;
            int c = a.compare(i0, i1 - i0, b, j0, j1 - j0);
            if (c != 0) return c < 0;
            i = i1, j = j1;
        } else {
            if (a[i] != b[j]) return (unsigned char)a[i] < (unsigned char)b[j];
            ++i, ++j;
        }
    }
    if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
    return a < b;  // equal by value ("pose_02" vs "pose_2"): any fixed order
}

bool is_pose_file(const std::string& path) {
    const std::string ext = lower_extension(path);
    return ext == ".ply" || ext == ".off" || ext == ".obj" || ext == ".stl" || ext == ".om";
}

namespace {

// The pose types, in the order messages list them (and ties sort).
constexpr const char* kPoseTypes[] = {".ply", ".off", ".obj", ".stl", ".om"};

// An absolute, normalised spelling of `p` with the symlinks of its existing part resolved.
// weakly_canonical alone leaves a relative path relative when its first element is missing.
std::string canonical_path(const fs::path& p) {
    std::error_code ec;
    fs::path abs = fs::absolute(p, ec);
    if (ec) return p.lexically_normal().string();
    fs::path c = fs::weakly_canonical(abs, ec);
    if (ec) return abs.lexically_normal().string();
    return c.string();
}

// One output of this run, prepared for matching against many candidate inputs.
class OutputName {
public:
    explicit OutputName(const std::string& output) : literal_(canonical_path(output)) {
        try {
            pattern_ = parse_frame_pattern(output);
        } catch (const InputError&) {
            pattern_.reset();  // not a pattern ("100%.glb"): a plain path
        }
        if (!pattern_) return;
        // The fixed directory before the field is canonicalised like the candidates; the
        // rest (name prefix, field, suffix) is matched as text.
        const std::string& prefix = pattern_->prefix;
        size_t slash = prefix.rfind('/');
        std::string dir = slash == std::string::npos ? "."
                          : slash == 0               ? "/"
                                                     : prefix.substr(0, slash);
        pattern_->prefix = slash == std::string::npos ? prefix : prefix.substr(slash + 1);
        dir_ = canonical_path(dir);
        if (dir_.empty() || dir_.back() != '/') dir_ += '/';
    }

    // `candidate` is canonical_path() of the file.
    bool matches(const std::string& candidate) const {
        if (candidate == literal_) return true;
        if (!pattern_ || candidate.compare(0, dir_.size(), dir_) != 0) return false;
        std::string_view rest = std::string_view(candidate).substr(dir_.size());
        const FramePattern& p = *pattern_;
        if (rest.size() <= p.prefix.size() + p.suffix.size() || !rest.starts_with(p.prefix) ||
            !rest.ends_with(p.suffix))
            return false;
        std::string_view field =
            rest.substr(p.prefix.size(), rest.size() - p.prefix.size() - p.suffix.size());
        std::string_view digits = field;
        while (!p.zero_pad && !digits.empty() && digits.front() == ' ') digits.remove_prefix(1);
        if (digits.empty() || digits.size() > 19) return false;
        for (char c : digits)
            if (c < '0' || c > '9') return false;
        int64_t frame = 0;
        auto r = std::from_chars(digits.data(), digits.data() + digits.size(), frame);
        if (r.ec != std::errc()) return false;
        return p.format(frame) == rest;  // exactly a name the pattern writes
    }

private:
    std::string literal_;
    std::optional<FramePattern> pattern_;  // prefix without its directory
    std::string dir_;                      // canonical, ending with '/'
};

// ".PLY", "ply" -> ".ply"; "" stays "". Throws for a type keybake does not read.
std::string pose_type(const std::string& ext) {
    if (ext.empty()) return {};
    std::string t = ext[0] == '.' ? ext : "." + ext;
    for (char& c : t)
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    for (const char* known : kPoseTypes)
        if (t == known) return t;
    throw InputError("--ext " + ext + ": not a pose type (use ply, off, obj, stl or om)");
}

std::string plural(size_t n, const std::string& one, const std::string& many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

class Expander {
public:
    explicit Expander(const InputOptions& options) : type_(pose_type(options.ext)) {
        for (const std::string& o : options.exclude) outputs_.emplace_back(o);
    }

    void add(const std::string& arg) {
        if (arg.size() > 1 && arg[0] == '@') return expand_list(arg.substr(1));
        std::error_code ec;
        auto status = fs::status(arg, ec);
        if (fs::is_directory(status))
            expand_directory(arg);
        else if (fs::exists(status))
            add_file(arg);
        else
            throw InputError(arg + ": no such file or directory");
    }

    std::vector<std::string> finish() {
        if (out_.empty() && !first_output_.empty())
            throw InputError(first_output_ +
                             ": is an output of this run, so not an input (no other inputs left)");
        return std::move(out_);
    }

private:
    bool is_output(const std::string& path) const {
        if (outputs_.empty()) return false;
        const std::string c = canonical_path(path);
        for (const OutputName& o : outputs_)
            if (o.matches(c)) return true;
        return false;
    }

    // A file named on the command line or in a list: kept unless this run writes it.
    void add_file(const std::string& path) {
        if (is_output(path)) {
            if (first_output_.empty()) first_output_ = path;
            return;
        }
        out_.push_back(path);
    }

    void expand_directory(const std::string& dir) {
        struct Entry {
            std::string name, type;
        };
        std::vector<Entry> entries;
        size_t hidden = 0, outputs = 0;
        std::error_code ec;
        for (const auto& entry : fs::directory_iterator(dir, ec)) {
            std::error_code type_ec;
            std::string name = entry.path().filename().string();
            if (!entry.is_regular_file(type_ec) || !is_pose_file(name)) continue;
            if (name[0] == '.') {  // hidden: editors' copies, temporary files…
                ++hidden;
                continue;
            }
            if (is_output(entry.path().string())) {
                ++outputs;
                continue;
            }
            entries.push_back({std::move(name), lower_extension(entry.path().string())});
        }
        if (ec) throw InputError(dir + ": cannot read directory: " + ec.message());

        // Count each type, most numerous first (ties in kPoseTypes order).
        std::vector<std::pair<std::string, size_t>> counts;
        for (const char* t : kPoseTypes) {
            size_t n = size_t(std::count_if(entries.begin(), entries.end(),
                                            [&](const Entry& e) { return e.type == t; }));
            if (n > 0) counts.emplace_back(t, n);
        }
        std::stable_sort(counts.begin(), counts.end(),
                         [](const auto& a, const auto& b) { return a.second > b.second; });
        if (type_.empty() && counts.size() > 1) {
            std::string list;
            for (const auto& [t, n] : counts)
                list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + t;
            throw InputError(dir + ": holds pose files of several types (" + list +
                             "): keep one type per directory or pick one with --ext " +
                             counts.front().first.substr(1));
        }
        size_t other_types = 0;
        if (!type_.empty()) {
            auto other = [&](const Entry& e) { return e.type != type_; };
            other_types = size_t(std::count_if(entries.begin(), entries.end(), other));
            entries.erase(std::remove_if(entries.begin(), entries.end(), other), entries.end());
        }
        if (entries.empty()) {
            std::vector<std::string> skipped;
            if (outputs) skipped.push_back(plural(outputs, "output", "outputs") + " of this run");
            if (hidden) skipped.push_back(plural(hidden, "hidden file", "hidden files"));
            if (other_types)
                skipped.push_back(plural(other_types, "file", "files") + " not " + type_ +
                                  " (--ext " + type_.substr(1) + ")");
            std::string note;
            for (const std::string& s : skipped) note += (note.empty() ? "; skipped " : ", ") + s;
            throw InputError(dir + ": directory has no pose files (.ply .off .obj .stl .om)" +
                             note);
        }
        std::sort(entries.begin(), entries.end(),
                  [](const Entry& a, const Entry& b) { return natural_less(a.name, b.name); });
        for (const Entry& e : entries) out_.push_back((fs::path(dir) / e.name).string());
    }

    void expand_list(const std::string& list) {
        std::ifstream in(list);
        if (!in) throw InputError(list + ": cannot open list file");
        fs::path base = fs::path(list).parent_path();
        std::string line;
        size_t named = 0;
        for (int number = 1; std::getline(in, line); ++number) {
            size_t a = line.find_first_not_of(" \t\r");
            if (a == std::string::npos || line[a] == '#') continue;
            size_t b = line.find_last_not_of(" \t\r");
            fs::path p = line.substr(a, b - a + 1);
            if (p.is_relative()) p = base / p;
            std::error_code ec;
            if (!fs::is_regular_file(p, ec))
                throw InputError(list + ": line " + std::to_string(number) +
                                 ": no such file: " + p.string());
            ++named;
            add_file(p.string());
        }
        if (named == 0) throw InputError(list + ": list file names no poses");
    }

    std::string type_;  // ".ply" (from options.ext) or "": directories hold one type
    std::vector<OutputName> outputs_;
    std::vector<std::string> out_;
    std::string first_output_;  // the first file given that is an output of this run
};

}  // namespace

bool is_output_of(const std::string& path, const std::string& output) {
    return OutputName(output).matches(canonical_path(path));
}

std::vector<std::string> expand_inputs(const std::vector<std::string>& args,
                                       const InputOptions& options) {
    Expander expander(options);
    for (const std::string& arg : args) expander.add(arg);
    return expander.finish();
}

void resolve_textures(Mesh& mesh, const std::string& path, bool first) {
    // A PLY's TextureFile is relative to its file (as MeshLab and Blender write it); the OBJ
    // reader resolves map_Kd against its MTL already.
    if (lower_extension(path) != ".ply") return;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    auto resolve = [&dir](std::string& texture) {
        if (texture.empty()) return;
        std::filesystem::path t(texture);
        if (t.is_relative()) t = dir / t;
        texture = t.lexically_normal().string();
    };
    if (first) resolve(mesh.texture);
    for (Material& m : mesh.materials) resolve(m.texture);
}

PoseSet load_poses(const std::vector<std::string>& paths, ThreadPool& pool,
                   std::vector<std::string>& warnings) {
    PoseSet set;
    // A batch of poses is read at once (one per thread); only a batch is held with its own
    // face list, so peak memory stays near one face list per thread.
    size_t batch = size_t(pool.thread_count());
    std::vector<Mesh> meshes(batch);
    for (size_t start = 0; start < paths.size(); start += batch) {
        size_t count = std::min(batch, paths.size() - start);
        pool.run(count, [&](size_t i) { meshes[i] = read_mesh(paths[start + i]); });
        for (size_t i = 0; i < count; ++i) {
            // A pose of no vertices would bake into empty (and, for glTF, invalid) files.
            if (start + i == 0 && meshes[i].vertex_count() == 0)
                throw InputError(paths[0] + ": no vertices (nothing to bake)");
            resolve_textures(meshes[i], paths[start + i], start + i == 0);
            for (std::string& w : meshes[i].warnings) warnings.push_back(std::move(w));
            std::string w = add_pose(set, std::move(meshes[i]), paths[start + i]);
            meshes[i] = Mesh();
            if (start + i == 0) {  // one block for every pose's positions (and colours)
                set.positions.reserve(paths.size(), set.positions.length());
                if (set.has_colors()) set.colors.reserve(paths.size(), set.colors.length());
            }
            if (!w.empty()) warnings.push_back(std::move(w));
        }
    }
    // Per-corner UVs (MeshLab) become per-vertex ones, splitting where corners disagree.
    split_corner_uvs(set);
    return set;
}

}  // namespace kb

#include "io/inputs.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/thread_pool.h"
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

void expand_directory(const std::string& dir, std::vector<std::string>& out) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        std::error_code type_ec;
        if (entry.is_regular_file(type_ec) && is_pose_file(entry.path().string()))
            names.push_back(entry.path().filename().string());
    }
    if (ec) throw InputError(dir + ": cannot read directory: " + ec.message());
    if (names.empty())
        throw InputError(dir + ": directory has no pose files (.ply .off .obj .stl .om)");
    std::sort(names.begin(), names.end(), natural_less);
    for (const auto& n : names) out.push_back((fs::path(dir) / n).string());
}

void expand_list(const std::string& list, std::vector<std::string>& out) {
    std::ifstream in(list);
    if (!in) throw InputError(list + ": cannot open list file");
    fs::path base = fs::path(list).parent_path();
    std::string line;
    size_t before = out.size();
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
        out.push_back(p.string());
    }
    if (out.size() == before) throw InputError(list + ": list file names no poses");
}

}  // namespace

std::vector<std::string> expand_inputs(const std::vector<std::string>& args) {
    std::vector<std::string> out;
    for (const std::string& arg : args) {
        if (arg.size() > 1 && arg[0] == '@') {
            expand_list(arg.substr(1), out);
            continue;
        }
        std::error_code ec;
        auto status = fs::status(arg, ec);
        if (fs::is_directory(status))
            expand_directory(arg, out);
        else if (fs::exists(status))
            out.push_back(arg);
        else
            throw InputError(arg + ": no such file or directory");
    }
    return out;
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
            std::string w = add_pose(set, std::move(meshes[i]), paths[start + i]);
            meshes[i] = Mesh();
            if (!w.empty()) warnings.push_back(std::move(w));
        }
    }
    return set;
}

}  // namespace kb

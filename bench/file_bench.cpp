#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/timing.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "io/gltf_writer.h"
#include "io/inputs.h"
#include "io/mesh_writers.h"
#include "samples/figure/blender_ply.h"
#include "samples/figure/figure.h"

namespace kb {

namespace {

using bench::key_name;
using clock_type = bench::Clock;

// A w x w grid of quads bent into a wave that moves with k: ~w^2 vertices.
Mesh wave_grid(size_t w, int k) {
    Mesh m;
    m.positions.reserve(3 * w * w);
    for (size_t y = 0; y < w; ++y)
        for (size_t x = 0; x < w; ++x) {
            double u = double(x) / double(w - 1), v = double(y) / double(w - 1);
            m.positions.push_back(float(u));
            m.positions.push_back(float(v));
            m.positions.push_back(float(0.1 * std::sin(6.28 * (u + 0.1 * k)) * std::cos(3.14 * v)));
        }
    m.face_offsets.push_back(0);
    for (size_t y = 0; y + 1 < w; ++y)
        for (size_t x = 0; x + 1 < w; ++x) {
            uint32_t a = uint32_t(y * w + x);
            m.face_indices.insert(m.face_indices.end(),
                                  {a, a + 1, a + 1 + uint32_t(w), a + uint32_t(w)});
            m.face_offsets.push_back(uint32_t(m.face_indices.size()));
        }
    return m;
}

// Writes `bytes` to one file in 1 MiB writes and fdatasyncs it: what `dd conv=fdatasync` does.
double sequential_write_seconds(const std::string& path, size_t bytes) {
    std::vector<char> block(size_t(1) << 20, 'k');
    auto start = clock_type::now();
    int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw OutputError(path + ": cannot create benchmark file");
    for (size_t left = bytes; left > 0;) {
        size_t n = std::min(left, block.size());
        if (::write(fd, block.data(), n) != ssize_t(n)) {
            ::close(fd);
            throw OutputError(path + ": benchmark write failed");
        }
        left -= n;
    }
    fdatasync(fd);
    ::close(fd);
    double t = seconds_since(start);
    std::filesystem::remove(path);
    return t;
}

// Reads every byte of `paths` in 1 MiB reads (the page cache as the bake finds it).
size_t read_all(const std::vector<std::string>& paths) {
    std::vector<char> block(size_t(1) << 20);
    size_t bytes = 0;
    for (const std::string& path : paths) {
        int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw InputError(path + ": cannot open benchmark file");
        for (ssize_t n; (n = ::read(fd, block.data(), block.size())) > 0;) bytes += size_t(n);
        ::close(fd);
    }
    return bytes;
}

// The I/O floor of a bake: reading its inputs' bytes, then writing and fdatasyncing as many
// bytes as it writes, in the same directory.
double io_floor_seconds(const std::vector<std::string>& inputs, size_t output_bytes,
                        const std::string& scratch) {
    auto start = clock_type::now();
    read_all(inputs);
    double t_read = seconds_since(start);
    return t_read + sequential_write_seconds(scratch, output_bytes);
}

}  // namespace

void bench_files(ThreadPool& pool, const BenchOptions& options, std::vector<BenchRow>& rows) {
    namespace fs = std::filesystem;
    const size_t w = 448;  // 200,704 vertices, 200,209 quads
    std::string dir = options.dir;
    fs::create_directories(dir);

    // Per-frame binary PLY through the real writer and bake loop.
    {
        PoseSet poses;
        for (int k = 0; k < 3; ++k) add_pose(poses, wave_grid(w, k), key_name(k));
        Timeline tl = make_timeline(3, 0, {}, options.quick ? 25 : 100);  // 11 / 41 frames
        FrameRange range{0, tl.frame_count()};
        auto backend = make_cpu_backend(poses, pool);
        auto sink =
            make_frame_mesh_writer(parse_frame_pattern((fs::path(dir) / "frame_%04d.ply").string()),
                                   "", MeshFormat::ply, false);
        auto start = clock_type::now();
        bake(BakeContext{poses, tl, Scheme::bezier2, range}, *backend, *sink);
        double t_ply = seconds_since(start);
        size_t bytes = 0;
        for (const auto& f : sink->outputs()) bytes += fs::file_size(f);
        // The disk's speed moves from one second to the next: the limit is the better of
        // two sequential writes, one with the frames still on disk and one after.
        std::string seq = (fs::path(dir) / "sequential.bin").string();
        double t_seq = sequential_write_seconds(seq, bytes);
        for (const auto& f : sink->outputs()) fs::remove(f);
        t_seq = std::min(t_seq, sequential_write_seconds(seq, bytes));
        BenchRow row;
        row.name = "per-frame PLY, 200k vertices";
        row.value = double(bytes) / t_ply * 1e-6;
        row.unit = "MB/s";
        row.limit = double(bytes) / t_seq * 1e-6;
        row.limit_name = "sequential write";
        row.target = 0.5;
        char note[96];
        std::snprintf(note, sizeof note, "%lld frames, %.1f MB each", (long long)range.count(),
                      double(bytes) / double(range.count()) * 1e-6);
        row.note = note;
        rows.push_back(row);
    }

    // glTF: 11 poses of the figure (~200k vertices, colours, normals) from binary PLY files
    // in Blender's layout to one .glb, parse included: `keybake bake DIR -o anim.glb`.
    {
        std::vector<std::string> paths;
        {
            FigureOptions fo;
            fo.target_vertices = 200000;
            std::vector<Mesh> meshes = make_figure_poses(fo);
            for (size_t k = 0; k < meshes.size(); ++k) {
                char name[32];
                std::snprintf(name, sizeof name, "/pose_%02zu.ply", k + 1);
                paths.push_back(dir + name);
                write_blender_ply(paths.back(), meshes[k]);
            }
        }
        auto start = clock_type::now();
        std::vector<std::string> warnings;
        PoseSet poses = load_poses_streamed(paths, pool, warnings);  // as the command reads
        Timeline tl = make_timeline(11, 0, {}, 30);
        auto backend = make_cpu_backend(poses, pool);
        GltfOptions o;
        auto sink = make_gltf_writer((fs::path(dir) / "anim.glb").string(), o, nullptr, &pool);
        bake(BakeContext{poses, tl, Scheme::bezier2, {0, tl.frame_count()}}, *backend, *sink);
        double t = seconds_since(start);
        BenchRow row;
        row.name = "glTF bake, 11 poses x 200k vertices";
        row.value = t;
        row.unit = "s";
        char note[128];
        std::snprintf(note, sizeof note,
                      "figure, %zu vertices + colours; parse + bake + write, %.1f MB .glb",
                      poses.vertex_count(),
                      double(fs::file_size((fs::path(dir) / "anim.glb").string())) * 1e-6);
        row.note = note;
        rows.push_back(row);
        for (const auto& p : paths) fs::remove(p);
        fs::remove((fs::path(dir) / "anim.glb").string());
    }

    // `keybake bake` to a .glb as it runs: 5 binary PLY poses of ~232k vertices read
    // streamed (pose 0, then a batch per pool thread as the writer goes), the morph targets
    // written as read, the file fsynced. Its floor: reading the inputs' bytes plus writing
    // and fsyncing the .glb's bytes; the better of a floor before and one after the bake.
    {
        const size_t gw = 482;  // 232,324 vertices
        std::vector<std::string> paths;
        for (int k = 0; k < 5; ++k) {
            paths.push_back(dir + "/wave_" + std::to_string(k) + ".ply");
            write_blender_ply(paths.back(), wave_grid(gw, k));
        }
        const std::string glb = (fs::path(dir) / "stream.glb").string();
        const std::string seq = (fs::path(dir) / "sequential.bin").string();
        size_t in_bytes = read_all(paths);  // and warms the page cache as the floor finds it
        auto start = clock_type::now();
        std::vector<std::string> warnings;
        PoseSet poses = load_poses_streamed(paths, pool, warnings);
        const double t_load = seconds_since(start);  // pose 0 read, the others checked
        Timeline tl = make_timeline(5, 0, {}, 30);
        auto backend = make_cpu_backend(poses, pool);
        auto sink = make_gltf_writer(glb, GltfOptions{}, nullptr, &pool);
        bake(BakeContext{poses, tl, Scheme::bezier2, {0, tl.frame_count()}}, *backend, *sink);
        double t_bake = seconds_since(start);
        const size_t out_bytes = fs::file_size(glb);
        double t_floor = io_floor_seconds(paths, out_bytes, seq);
        fs::remove(glb);
        t_floor = std::min(t_floor, io_floor_seconds(paths, out_bytes, seq));
        const double mb = double(in_bytes + out_bytes) * 1e-6;
        BenchRow row;
        row.name = "glb bake vs I/O floor, 5 x 232k";
        row.value = mb / t_bake;  // bytes read and written per second, so higher is better
        row.unit = "MB/s";
        row.limit = mb / t_floor;
        row.limit_name = "read + write + fsync";
        row.target = 0.5;  // the bake within 2x its floor
        char note[192];
        std::snprintf(note, sizeof note,
                      "bake %.3f s (load %.3f s) vs floor %.3f s: %.2fx; %.1f MB in, %.1f MB "
                      ".glb, %d threads",
                      t_bake, t_load, t_floor, t_bake / t_floor, double(in_bytes) * 1e-6,
                      double(out_bytes) * 1e-6, pool.thread_count());
        row.note = note;
        rows.push_back(row);
        for (const auto& p : paths) fs::remove(p);
    }
}

}  // namespace kb

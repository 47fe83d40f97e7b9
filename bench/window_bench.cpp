// The keyframe window's rows: a slice's time and peak memory at 10 and 100 keyframes, and a
// 1000-keyframe sequence baked whole with memory flat. Each bake is `keybake bake` itself,
// run as a child process (this binary, /proc/self/exe) so its peak RSS is its own.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/timing.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "samples/figure/blender_ply.h"
#include "samples/figure/figure.h"

extern char** environ;

namespace kb {

namespace {

namespace fs = std::filesystem;

struct ChildRun {
    double seconds = 0;
    double peak_mb = 0;  // the child's own peak RSS (--json peak_memory_mib), MB
};

// Runs this binary with `args` and --json (its summary into `json_path`); throws when it
// fails. The child's peak memory is the one it reports: getrusage's ru_maxrss of a spawned
// child counts this process's pages too.
ChildRun run_self(std::vector<std::string> args, const std::string& json_path) {
    std::vector<std::string> all = {"keybake"};
    all.insert(all.end(), args.begin(), args.end());
    all.push_back("--json");
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, json_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    auto start = bench::Clock::now();
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, "/proc/self/exe", &files, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    if (spawned != 0) throw OutputError("bench: cannot start /proc/self/exe");
    int status = 0;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw OutputError("bench: keybake " + args.front() + " failed (exit " +
                          std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
    const double seconds = seconds_since(start);
    std::ifstream in(json_path);
    nlohmann::json j = nlohmann::json::parse(in);
    return {seconds, j.value("peak_memory_mib", 0.0) * double(1 << 20) * 1e-6};
}

// `keyframes` walk poses of the figure in Blender's PLY layout under `dir`; the walk cycle's
// `distinct` poses repeat (the files are distinct, so each is read from its own file).
// Returns the bytes of the faces (offsets and indices, as a pose set holds them).
size_t write_poses(const std::string& dir, int keyframes, size_t vertices, int distinct) {
    fs::create_directories(dir);
    FigureOptions o;
    o.keyframes = std::min(keyframes, distinct);
    o.target_vertices = vertices;
    o.motion = FigureOptions::Motion::walk;
    std::vector<Mesh> poses = make_figure_poses(o);
    char name[32];
    for (int k = 0; k < keyframes; ++k) {
        std::snprintf(name, sizeof name, "/walk_%04d.ply", k);
        write_blender_ply(dir + name, poses[size_t(k) % poses.size()]);
    }
    return 4 * (poses[0].face_offsets.size() + poses[0].face_indices.size());
}

}  // namespace

void bench_window(const BenchOptions& options, std::vector<BenchRow>& rows) {
    const size_t m = options.quick ? 20000 : 200000;
    const std::string root = (fs::path(options.dir) / "window").string();
    const int keys[2] = {10, 100};
    ChildRun slice[2];
    for (int i = 0; i < 2; ++i) {
        const std::string in = root + "/in" + std::to_string(keys[i]);
        write_poses(in, keys[i], m, 25);
        // Frames 30:40 lie in the second bezier2 segment whatever the keyframe count.
        ChildRun best;
        for (int run = 0; run < 3; ++run) {
            fs::remove_all(root + "/out");
            ChildRun r = run_self(
                {"bake", in, "-o", root + "/out/f_%04d.ply", "--frames", "30:40", "-q", "-y"},
                root + "/run.json");
            if (run == 0 || r.seconds < best.seconds) best.seconds = r.seconds;
            best.peak_mb = std::max(best.peak_mb, r.peak_mb);
        }
        slice[i] = best;
        fs::remove_all(in);
    }
    char note[128];
    std::snprintf(note, sizeof note, "figure %zuk vertices, binary PLY; stays <= 1.5 (issue 17)",
                  m / 1000);
    rows.push_back({"slice of 10 frames, 100 keys: time", slice[1].seconds, "s", slice[0].seconds,
                    "10 keys", 0, note});
    std::snprintf(note, sizeof note, "peak RSS of the same runs; stays <= 1.15");
    rows.push_back({"slice of 10 frames, 100 keys: peak RSS", slice[1].peak_mb, "MB",
                    slice[0].peak_mb, "10 keys", 0, note});

    // 1000 keyframes baked whole into one PC2 (at 2 fps: 400 frames), memory flat: against
    // the window's bound, (support 3 + 4) * m * 12 bytes + faces + 64 MiB.
    {
        const size_t big_m = options.quick ? 5000 : 50000;
        const std::string in = root + "/in1000";
        const size_t faces = write_poses(in, 1000, big_m, 25);
        ChildRun r = run_self({"bake", in, "-o", root + "/seq.pc2", "--fps", "2", "-q", "-y"},
                              root + "/run.json");
        const double bound = (7.0 * double(big_m) * 12 + double(faces) + 64.0 * (1 << 20)) * 1e-6;
        std::snprintf(note, sizeof note, "%zuk vertices, %.2f s for 400 frames (%.0f MB PC2)",
                      big_m / 1000, r.seconds, double(fs::file_size(root + "/seq.pc2")) * 1e-6);
        rows.push_back({"1000 keys baked whole: peak RSS", r.peak_mb, "MB", bound,
                        "(w+4)m12+faces+64MiB", 0, note});
        fs::remove_all(in);
        fs::remove(root + "/seq.pc2");
    }
    fs::remove_all(root);
}

}  // namespace kb

// Output safety through the keybake binary: the guarantees "Outputs are atomic" and
// "Interruption" of docs/reliability.md#what-is-guaranteed, with the exit codes of
// docs/usage.md#exit-codes. An output directory that cannot be created, a read-only one, a
// full disk and a failing write each give exit 1, a message naming the file and the cause,
// and leave no partial or temporary file and every previous good output untouched; SIGINT /
// SIGTERM during a bake keep every complete frame, leave no temporary file, exit 130 / 143,
// and running the same command again gives the outputs of an uninterrupted run.
//
// Read-only and full file systems are tmpfs mounts in a mount namespace of their own, held
// by a child process and reached through /proc/<child>/root, so nothing on the machine
// changes and the mount goes when the child does. Where mounting is not permitted, the
// read-only case uses chmod (not for root, whom it does not stop: then it is skipped) and
// the full disk is skipped; a failing write is still tested with RLIMIT_FSIZE (EFBIG).
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "samples/figure/figure.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

// ---- A private tmpfs.

class PrivateTmpfs {
public:
    PrivateTmpfs() = default;
    PrivateTmpfs(const PrivateTmpfs&) = delete;
    PrivateTmpfs& operator=(const PrivateTmpfs&) = delete;
    ~PrivateTmpfs() {
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
        if (to_child_ >= 0) close(to_child_);
        if (from_child_ >= 0) close(from_child_);
    }

    // Mounts a tmpfs with `options` ("size=2m") on the existing directory `dir`. Returns ""
    // or why it could not.
    std::string mount(const std::string& dir, const std::string& options) {
        int down[2], up[2];
        if (pipe(down) != 0 || pipe(up) != 0) return "pipe failed";
        pid_ = fork();
        if (pid_ == 0) {
            close(down[1]);
            close(up[0]);
            auto reply = [&](int err) {
                if (write(up[1], &err, sizeof err) != sizeof err) _exit(1);
            };
            if (unshare(CLONE_NEWNS) != 0) {
                reply(errno);
                _exit(0);
            }
            if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
                ::mount("tmpfs", dir.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) !=
                    0) {
                reply(errno);
                _exit(0);
            }
            reply(0);
            char command;
            while (read(down[0], &command, 1) == 1) {  // 'r': make it read-only
                int flags = MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV;
                reply(::mount("tmpfs", dir.c_str(), "tmpfs", flags, options.c_str()) == 0 ? 0
                                                                                          : errno);
            }
            _exit(0);
        }
        close(down[0]);
        close(up[1]);
        to_child_ = down[1];
        from_child_ = up[0];
        int err = -1;
        if (read(from_child_, &err, sizeof err) != sizeof err) return "the helper died";
        if (err != 0) return std::string("mount tmpfs: ") + std::strerror(err);
        root_ = "/proc/" + std::to_string(pid_) + "/root" + dir;
        return {};
    }

    std::string remount_read_only() {
        int err = -1;
        if (write(to_child_, "r", 1) != 1 || read(from_child_, &err, sizeof err) != sizeof err)
            return "the helper died";
        return err == 0 ? std::string() : std::string("remount: ") + std::strerror(err);
    }

    // The mounted directory, as this process and its children see it.
    const std::string& path() const { return root_; }

private:
    pid_t pid_ = -1;
    int to_child_ = -1, from_child_ = -1;
    std::string root_;
};

// ---- Poses, reference outputs, what is in a directory.

struct Poses {
    std::string dir;
    std::vector<std::string> paths;
};

std::map<size_t, Poses>& poses_made() {
    static std::map<size_t, Poses> made;
    return made;
}

// The pose files are large: removed when the test program ends.
class RemovePoses : public ::testing::Environment {
public:
    void TearDown() override {
        for (const auto& [size, p] : poses_made()) fs::remove_all(p.dir);
    }
};
[[maybe_unused]] const ::testing::Environment* const kRemovePoses =
    ::testing::AddGlobalTestEnvironment(new RemovePoses);

// 11 poses of the figure (colours, quads and fans), written once per size.
const Poses& figure_poses(size_t vertices) {
    std::map<size_t, Poses>& made = poses_made();
    auto it = made.find(vertices);
    if (it != made.end() && fs::exists(it->second.dir)) return it->second;
    made.erase(vertices);
    Poses p;
    p.dir = test::scratch_dir("safety_poses_" + std::to_string(vertices));
    FigureOptions o;
    o.keyframes = 11;
    o.target_vertices = vertices;
    auto meshes = make_figure_poses(o);
    for (size_t k = 0; k < meshes.size(); ++k) {
        p.paths.push_back(p.dir + "/pose_" + std::to_string(k) + ".ply");
        test::write_test_ply(p.paths.back(), meshes[k]);
    }
    return made.emplace(vertices, p).first->second;
}

std::vector<std::string> bake_args(const Poses& p, const std::string& output,
                                   const std::vector<std::string>& more = {}) {
    std::vector<std::string> a = {"bake", p.dir, "-o", output, "--threads", "2", "-q"};
    a.insert(a.end(), more.begin(), more.end());
    return a;
}

// File name -> size and 64-bit FNV-1a hash of the contents, for every plain file in `dir`
// (hundreds of frames of megabytes each: not all held in memory).
std::map<std::string, std::string> contents(const std::string& dir) {
    std::map<std::string, std::string> m;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        std::string bytes = test::read_file(e.path().string());
        uint64_t h = 14695981039346656037ull;
        for (char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
        m[e.path().filename().string()] = std::to_string(bytes.size()) + ":" + std::to_string(h);
    }
    return m;
}

std::vector<std::string> temporaries(const std::string& dir) {
    std::vector<std::string> t;
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
        std::string n = e.path().filename().string();
        if (n.find(".kbtmp") != std::string::npos) t.push_back(n);
    }
    return t;
}

void expect_exit1(const test::RunResult& r, const std::string& path_part,
                  const std::string& cause) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("Error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(path_part), std::string::npos) << "the message names no file: " << r.err;
    EXPECT_NE(r.err.find(cause), std::string::npos) << "the message gives no cause: " << r.err;
}

// ---- Directories that cannot be created or written.

TEST(OutputSafety, OutputDirectoryThatCannotBeCreated) {
    const Poses& p = figure_poses(2000);
    std::string d = test::scratch_dir("safety_nodir");
    test::write_file(d + "/blocker", "a file where a directory should be\n");
    for (const std::string& out : test::every_bake_output(d + "/blocker/sub")) {
        auto r = run_keybake(bake_args(p, out));
        expect_exit1(r, d + "/blocker", "cannot create");
        EXPECT_EQ(test::read_file(d + "/blocker"), "a file where a directory should be\n");
    }
    EXPECT_EQ(contents(d).size(), 1u);
}

TEST(OutputSafety, ReadOnlyOutputDirectory) {
    const Poses& p = figure_poses(2000);
    std::string d = test::scratch_dir("safety_readonly");
    PrivateTmpfs fs_;
    std::string dir, cause;
    std::string why = fs_.mount(d, "size=16m");
    if (why.empty()) {
        dir = fs_.path();
        cause = "Read-only file system";
    } else if (geteuid() != 0) {
        dir = d;
        cause = "Permission denied";
    } else {
        GTEST_SKIP() << "root ignores directory permissions and " << why
                     << ": no read-only directory can be made here";
    }
    // A previous good output in it must survive.
    ASSERT_EQ(run_keybake(bake_args(p, dir + "/f_%04d.ply", {"--frames", "0:2"})).code, 0);
    ASSERT_EQ(run_keybake(bake_args(p, dir + "/anim.glb")).code, 0);
    auto before = contents(dir);
    ASSERT_EQ(before.size(), 3u);
    if (why.empty())
        ASSERT_EQ(fs_.remount_read_only(), "");
    else
        ASSERT_EQ(chmod(dir.c_str(), 0555), 0);

    for (const std::string& out : test::every_bake_output(dir)) {
        auto r = run_keybake(bake_args(p, out));
        expect_exit1(r, dir, cause);
    }
    EXPECT_EQ(contents(dir), before) << "a failed run changed a previous output";
    EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
    if (!why.empty()) chmod(dir.c_str(), 0755);
}

// ---- Full disk and failing writes.

TEST(OutputSafety, FullDiskKeepsCompleteFramesAndLeavesNoPartialFile) {
    const Poses& p = figure_poses(20000);  // frames of about 0.6 MB
    std::string ref = test::scratch_dir("safety_full_ref");
    ASSERT_EQ(run_keybake(bake_args(p, ref + "/f_%04d.ply")).code, 0);
    auto reference = contents(ref);
    ASSERT_EQ(reference.size(), 61u);
    size_t frame_bytes = std::stoul(reference.begin()->second);  // "size:hash"

    std::string d = test::scratch_dir("safety_full");
    PrivateTmpfs tmpfs;
    // Room for 3 frames and a half.
    std::string why = tmpfs.mount(d, "size=" + std::to_string(frame_bytes * 7 / 2 / 1024) + "k");
    if (!why.empty())
        GTEST_SKIP() << why << ": no small file system can be mounted here (the failing-write "
                     << "path is still tested by WriteFailureLeavesPreviousOutputsIntact)";
    const std::string dir = tmpfs.path();

    auto r = run_keybake(bake_args(p, dir + "/f_%04d.ply"));
    expect_exit1(r, dir + "/f_0003.ply", "No space left on device");
    auto written = contents(dir);
    EXPECT_EQ(written.size(), 3u);
    for (const auto& [name, bytes] : written)
        EXPECT_TRUE(bytes == reference[name]) << name << " is not the complete frame";
    EXPECT_EQ(temporaries(dir), std::vector<std::string>{});

    // One big file: nothing at all, and the space is free again.
    for (const std::string& out : test::every_bake_output(dir, OutputFiles::one)) {
        r = run_keybake(bake_args(p, out, {"--fps", "120"}));
        expect_exit1(r, out.substr(0, out.size() - 4), "No space left on device");
        EXPECT_EQ(contents(dir), written) << out;
        EXPECT_EQ(temporaries(dir), std::vector<std::string>{}) << out;
    }
}

TEST(OutputSafety, WriteFailureLeavesPreviousOutputsIntact) {
    const Poses& p = figure_poses(20000);
    std::string d = test::scratch_dir("safety_fsize");
    ASSERT_EQ(run_keybake(bake_args(p, d + "/f_%04d.ply", {"--frames", "0:3"})).code, 0);
    ASSERT_EQ(run_keybake(bake_args(p, d + "/anim.glb")).code, 0);
    ASSERT_EQ(run_keybake(bake_args(p, d + "/anim.pc2")).code, 0);
    auto before = contents(d);
    ASSERT_EQ(before.size(), 6u);  // 3 frames, anim.glb, anim.pc2 and its rest mesh anim.ply

    test::RunOptions limited;
    limited.file_size_bytes = 100 * 1024;  // every output here is larger
    // Other times: every output would change, none may.
    for (const std::string& out : test::every_bake_output(d)) {
        auto r = run_keybake(bake_args(p, out, {"--fps", "24"}), limited);
        expect_exit1(r, d + "/", "File too large");
    }
    EXPECT_EQ(contents(d), before);
    EXPECT_EQ(temporaries(d), std::vector<std::string>{});
}

// ---- Interruption.

// keybake started in the background, stderr kept in a file.
struct Background {
    pid_t pid = -1;
    std::string err_path;

    Background(const std::vector<std::string>& args, const std::string& err_file)
        : err_path(err_file) {
        pid = fork();
        if (pid == 0) {
            int err = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            int null = open("/dev/null", O_WRONLY);
            dup2(null, 1);
            dup2(err, 2);
            std::vector<std::string> copy = args;
            std::vector<char*> argv;
            std::string exe = KEYBAKE_EXE;
            argv.push_back(exe.data());
            for (auto& a : copy) argv.push_back(a.data());
            argv.push_back(nullptr);
            execv(exe.c_str(), argv.data());
            _exit(127);
        }
    }
    int wait() {
        int status = 0;
        waitpid(pid, &status, 0);
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    ~Background() {
        if (pid > 0) {
            kill(pid, SIGKILL);
            waitpid(pid, nullptr, 0);
        }
    }
};

size_t final_files(const std::string& dir) {
    size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().filename().string().find(".kbtmp") == std::string::npos) ++n;
    return n;
}

class Interrupted : public ::testing::TestWithParam<int> {};

TEST_P(Interrupted, KeepsCompleteFramesLeavesNoTemporariesAndResumes) {
    const int sig = GetParam();
    // Big enough frames (1.7 MB) that the bake is still running when the signal comes.
    const Poses& p = figure_poses(50000);
    const std::vector<std::string> more = {"--fps", "60"};
    std::string ref = test::scratch_dir("safety_int_ref");
    ASSERT_EQ(run_keybake(bake_args(p, ref + "/f_%04d.ply", more)).code, 0);
    auto reference = contents(ref);
    ASSERT_EQ(reference.size(), 121u);
    fs::remove_all(ref);

    std::string dir =
        test::scratch_dir(std::string("safety_int_") + (sig == SIGINT ? "int" : "term"));
    std::string err = dir + ".stderr";
    Background bake(bake_args(p, dir + "/f_%04d.ply", more), err);
    auto start = std::chrono::steady_clock::now();
    while (final_files(dir) < 3) {
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120));
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    kill(bake.pid, sig);
    int code = bake.wait();
    std::string message = test::read_file(err);
    ASSERT_EQ(code, 128 + sig) << message;
    EXPECT_NE(message.find(sig == SIGINT ? "Interrupted (SIGINT)" : "Interrupted (SIGTERM)"),
              std::string::npos)
        << message;
    EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
    auto kept = contents(dir);
    EXPECT_GE(kept.size(), 3u);
    EXPECT_LT(kept.size(), reference.size()) << "the signal came after the bake ended";
    for (const auto& [name, bytes] : kept)
        EXPECT_TRUE(bytes == reference[name]) << name << " is not complete";
    // The message counts every file kept, the frames whose commit was in flight included.
    EXPECT_NE(message.find(": " + std::to_string(kept.size()) + " complete output file(s) kept"),
              std::string::npos)
        << kept.size() << " files kept; " << message;

    // The same command again: the outputs of an uninterrupted run.
    ASSERT_EQ(run_keybake(bake_args(p, dir + "/f_%04d.ply", more)).code, 0);
    auto again = contents(dir);
    EXPECT_EQ(again.size(), reference.size());
    for (const auto& [name, bytes] : reference)
        EXPECT_TRUE(again[name] == bytes) << name << " differs from the uninterrupted run";
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupted, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& param_info) {
                             return std::string(param_info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

// The same for `keybake render`, when this keybake has the renderer (--version says so).
TEST(OutputSafety, InterruptedRenderKeepsCompleteImagesAndResumes) {
    if (run_keybake({"--version"}).out.find("png") == std::string::npos)
        GTEST_SKIP() << "this keybake is built without the renderer (KEYBAKE_RENDER=OFF)";
    const Poses& p = figure_poses(20000);
    auto render = [&](const std::string& out) {
        return std::vector<std::string>{"render",    p.dir,      "-o",  out,     "--width",
                                        "160",       "--height", "120", "--fps", "30",
                                        "--threads", "2",        "-q"};
    };
    std::string ref = test::scratch_dir("safety_render_ref");
    auto r = run_keybake(render(ref + "/f_%04d.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    auto reference = contents(ref);
    ASSERT_EQ(reference.size(), 61u);

    std::string dir = test::scratch_dir("safety_render");
    Background job(render(dir + "/f_%04d.png"), dir + ".stderr");
    auto start = std::chrono::steady_clock::now();
    while (final_files(dir) < 3) {
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120));
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    kill(job.pid, SIGTERM);
    ASSERT_EQ(job.wait(), 143) << test::read_file(dir + ".stderr");
    EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
    auto kept = contents(dir);
    EXPECT_GE(kept.size(), 3u);
    EXPECT_LT(kept.size(), reference.size()) << "the signal came after the render ended";
    for (const auto& [name, bytes] : kept)
        EXPECT_TRUE(bytes == reference[name]) << name << " is not complete";
    r = run_keybake(render(dir + "/f_%04d.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contents(dir) == reference) << "the resumed render differs";
    fs::remove_all(ref);
    fs::remove_all(dir);
}

// A cache that only appears at the end: an interrupted run leaves nothing, and a previous
// good file of that name untouched.
TEST(OutputSafety, InterruptedPointCacheKeepsThePreviousOne) {
    const Poses& p = figure_poses(100000);
    std::string dir = test::scratch_dir("safety_int_pc2");
    std::string out = dir + "/anim.pc2";
    ASSERT_EQ(run_keybake(bake_args(p, out, {"--frames", "0:2"})).code, 0);
    auto before = contents(dir);
    ASSERT_EQ(before.size(), 2u);  // anim.pc2 and its rest mesh anim.ply
    // Signal once the cache being written is over 8 MB (of about 290 MB).
    Background bake(bake_args(p, out, {"--fps", "120"}), dir + ".stderr");
    auto start = std::chrono::steady_clock::now();
    for (bool big = false; !big;) {
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120));
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.path().filename().string().rfind(".anim.pc2.kbtmp", 0) == 0)
                big = big || e.file_size(ec) > (8u << 20);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    kill(bake.pid, SIGTERM);
    EXPECT_EQ(bake.wait(), 143) << test::read_file(dir + ".stderr");
    EXPECT_EQ(contents(dir), before);
    EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
    fs::remove_all(dir);
}

// A signal while the poses are still being read: nothing is written, and a previous output
// stays as it was. The poses are OBJ files, read through OpenMesh: 11 of the figure's 20k
// vertices take about 0.4 s to load here, so that every signal lands while they are read
// (11 binary PLY poses of 100k vertices are loaded in under 10 ms now).
TEST(OutputSafety, SignalDuringLoadingWritesNothing) {
    Poses p;
    p.dir = test::scratch_dir("safety_int_load_poses");
    ASSERT_EQ(run_keybake({"bake", figure_poses(20000).dir, "-o", p.dir + "/pose_%02d.obj",
                           "--frames", "0:11", "-q"})
                  .code,
              0);
    std::string dir = test::scratch_dir("safety_int_load");
    ASSERT_EQ(run_keybake(bake_args(p, dir + "/anim.glb", {"--frames", "0:2"})).code, 0);
    const auto before = contents(dir);
    for (const std::string& out : {dir + "/anim.glb", dir + "/frames/f_%04d.ply"}) {
        for (int delay_ms : {0, 10, 40}) {
            Background bake(bake_args(p, out), dir + ".stderr");
            std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
            kill(bake.pid, SIGINT);
            auto signalled = std::chrono::steady_clock::now();
            int code = bake.wait();
            double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
            EXPECT_EQ(code, 130) << out << " after " << delay_ms
                                 << " ms: " << test::read_file(dir + ".stderr");
            EXPECT_EQ(contents(dir), before) << out << " after " << delay_ms << " ms";
            EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
            if (fs::exists(dir + "/frames")) {
                EXPECT_EQ(final_files(dir + "/frames"), 0u);
            }
            RecordProperty("exit_seconds_after_" + std::to_string(delay_ms) + "ms",
                           std::to_string(seconds));
        }
    }
    fs::remove_all(dir);
    fs::remove_all(p.dir);
}

}  // namespace
}  // namespace kb

#include "tests/support/fixtures.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace kb::test {

namespace {

// This test program's scratch root: $TMPDIR/keybake-test-<pid>. ctest runs each test in its
// own process, so every test gets its own root.
std::filesystem::path scratch_root() {
    const char* tmp = std::getenv("TMPDIR");
    return std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
           ("keybake-test-" + std::to_string(getpid()));
}

// The root is removed when the program ends (pose sets of hundreds of MB otherwise pile up
// run after run), unless a test failed, whose files are then worth a look, or
// KEYBAKE_KEEP_SCRATCH is set.
class RemoveScratchRoot : public ::testing::Environment {
public:
    void TearDown() override {
        const std::filesystem::path root = scratch_root();
        std::error_code ec;
        if (!std::filesystem::exists(root, ec)) return;
        const char* keep = std::getenv("KEYBAKE_KEEP_SCRATCH");
        if ((keep && *keep) || ::testing::UnitTest::GetInstance()->Failed()) {
            std::fprintf(stderr, "keybake tests: scratch files kept in %s\n", root.c_str());
            return;
        }
        std::filesystem::remove_all(root, ec);
    }
};
[[maybe_unused]] const ::testing::Environment* const kRemoveScratchRoot =
    ::testing::AddGlobalTestEnvironment(new RemoveScratchRoot);

}  // namespace

std::string scratch_dir(const std::string& name) {
    std::filesystem::path dir = scratch_root() / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + path);
}

std::string read_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error("cannot read " + path);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

bool address_sanitizer_build() {
#if defined(__SANITIZE_ADDRESS__)
    return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    return true;
#else
    return false;
#endif
#else
    return false;
#endif
}

RunResult run_keybake(const std::vector<std::string>& args, const RunOptions& options) {
    // Everything the child needs is made before fork(): tests may run keybake from several
    // threads, and the child of a threaded process should only call async-signal-safe
    // functions. CLOEXEC: no other child inherits this run's pipes.
    std::string exe = KEYBAKE_EXE;
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    argv.push_back(exe.data());
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const bool limit_as = options.address_space_bytes > 0 && !address_sanitizer_build();
    int out_pipe[2], err_pipe[2];
    if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0)
        throw std::runtime_error("pipe failed");
    pid_t pid = fork();
    if (pid == 0) {
        dup2(out_pipe[1], 1);  // the duplicates are not close-on-exec
        dup2(err_pipe[1], 2);
        if (limit_as) {
            rlimit lim = {options.address_space_bytes, options.address_space_bytes};
            if (setrlimit(RLIMIT_AS, &lim) != 0) _exit(126);
        }
        if (options.file_size_bytes > 0) {
            signal(SIGXFSZ, SIG_IGN);  // kept across exec: writes fail with EFBIG instead
            rlimit lim = {options.file_size_bytes, options.file_size_bytes};
            if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(126);
        }
        execv(exe.c_str(), argv.data());
        _exit(127);
    }
    if (pid < 0) {
        for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
        throw std::runtime_error("fork failed");
    }
    close(out_pipe[1]);
    close(err_pipe[1]);
    RunResult r;
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* sinks[2] = {&r.out, &r.err};
    int open_count = 2;
    char buf[65536];
    while (open_count > 0) {
        if (poll(fds, 2, -1) < 0) break;
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            ssize_t n = read(fds[i].fd, buf, sizeof buf);
            if (n > 0) {
                sinks[i]->append(buf, size_t(n));
            } else {
                close(fds[i].fd);
                fds[i].fd = -1;
                --open_count;
            }
        }
    }
    int status = 0;
    struct rusage usage = {};
    wait4(pid, &status, 0, &usage);
    r.max_rss_kib = usage.ru_maxrss;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

void write_test_ply(const std::string& path, const Mesh& mesh) {
    std::string s = "ply\nformat binary_little_endian 1.0\ncomment keybake test fixture\n";
    s += "element vertex " + std::to_string(mesh.vertex_count()) + "\n";
    s += "property float x\nproperty float y\nproperty float z\n";
    if (mesh.has_colors())
        s +=
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
    s += "element face " + std::to_string(mesh.face_count()) + "\n";
    s += "property list uchar int vertex_indices\nend_header\n";
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        s.append(reinterpret_cast<const char*>(&mesh.positions[3 * v]), 12);
        if (mesh.has_colors())
            for (int c = 0; c < 4; ++c)
                s.push_back(char(std::lround(mesh.colors[4 * v + c] * 255.0f)));
    }
    for (size_t f = 0; f < mesh.face_count(); ++f) {
        uint32_t a = mesh.face_offsets[f], b = mesh.face_offsets[f + 1];
        s.push_back(char(b - a));
        for (uint32_t i = a; i < b; ++i) {
            int32_t idx = int32_t(mesh.face_indices[i]);
            s.append(reinterpret_cast<const char*>(&idx), 4);
        }
    }
    write_file(path, s);
}

namespace {
uint32_t crc32_of(const std::string& bytes) {
    uint32_t c = 0xFFFFFFFFu;
    for (unsigned char b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}
void put_be32(std::string& s, uint32_t v) {
    for (int k = 3; k >= 0; --k) s.push_back(char((v >> (8 * k)) & 0xFF));
}
}  // namespace

std::string write_test_png(const std::string& path, uint32_t w, uint32_t h,
                           const std::vector<uint8_t>& rgb) {
    std::string raw;  // filter byte 0 + the row
    for (uint32_t y = 0; y < h; ++y) {
        raw.push_back(0);
        raw.append(reinterpret_cast<const char*>(rgb.data()) + size_t(y) * w * 3, size_t(w) * 3);
    }
    std::string z = "\x78\x01";  // zlib header, then stored blocks of up to 65535 bytes
    uint32_t a = 1, b = 0;
    for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    for (size_t at = 0; at < raw.size() || at == 0; at += 65535) {
        size_t n = std::min<size_t>(65535, raw.size() - at);
        z.push_back(at + n >= raw.size() ? 1 : 0);
        z.push_back(char(n & 0xFF)), z.push_back(char(n >> 8));
        z.push_back(char(~n & 0xFF)), z.push_back(char((~n >> 8) & 0xFF));
        z.append(raw, at, n);
        if (n == 0) break;
    }
    put_be32(z, (b << 16) | a);
    std::string png = "\x89PNG\r\n\x1a\n";
    auto chunk = [&](const char* type, const std::string& data) {
        put_be32(png, uint32_t(data.size()));
        std::string body = std::string(type, 4) + data;
        png += body;
        put_be32(png, crc32_of(body));
    };
    std::string ihdr;
    put_be32(ihdr, w);
    put_be32(ihdr, h);
    ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB
    chunk("IHDR", ihdr);
    chunk("IDAT", z);
    chunk("IEND", "");
    write_file(path, png);
    return png;
}

std::string write_textured_quad_poses(const std::string& dir, const std::string& spelling) {
    std::filesystem::create_directories(dir);
    write_test_png(dir + "/quad.png", 2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 0});
    const std::string u = spelling.substr(0, spelling.find(' ')),
                      v = spelling.substr(spelling.find(' ') + 1);
    for (int k = 0; k < 3; ++k) {
        char z_text[16];
        std::snprintf(z_text, sizeof z_text, "%g", 0.25 * k);
        const std::string z = z_text;
        write_file(dir + "/quad_" + std::to_string(k) + ".ply",
                   "ply\nformat ascii 1.0\ncomment TextureFile quad.png\nelement vertex 4\n"
                   "property float x\nproperty float y\nproperty float z\nproperty float " +
                       u + "\nproperty float " + v +
                       "\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 " +
                       z + " 0 0\n1 0 " + z + " 1 0\n1 1 " + z + " 1 1\n0 1 " + z +
                       " 0 1\n3 0 1 2\n3 0 2 3\n");
    }
    return dir;
}

std::vector<std::string> every_bake_output(const std::string& dir,
                                           std::optional<OutputFiles> files) {
    std::vector<std::string> outputs;
    for (const OutputFormat& f : output_formats())
        if (f.command == OutputCommand::bake && (!files || f.files == *files))
            outputs.push_back(dir + "/" + f.example);
    return outputs;
}

std::string write_tetra_poses(const std::string& dir, size_t poses) {
    std::filesystem::create_directories(dir);
    for (size_t k = 0; k < poses; ++k) {
        Mesh m;
        float s = 1.0f + 0.1f * float(k);
        m.positions = {0, 0, 0, s, 0, 0, 0, s, 0, 0, 0, s};
        m.face_offsets = {0, 3, 6, 9, 12};
        m.face_indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
        write_test_ply(dir + "/t" + std::to_string(k) + ".ply", m);
    }
    return dir;
}

PoseSet random_pose_set(size_t keys, size_t vertices, bool colors, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    PoseSet set;
    for (size_t k = 0; k < keys; ++k) {
        Mesh m;
        for (size_t i = 0; i < 3 * vertices; ++i) m.positions.push_back(d(rng));
        if (colors)
            for (size_t i = 0; i < 4 * vertices; ++i) m.colors.push_back(0.5f + 0.5f * d(rng));
        m.face_offsets = {0, 3};
        m.face_indices = {0, 1, 2};
        add_pose(set, std::move(m), "pose" + std::to_string(k));
    }
    return set;
}

}  // namespace kb::test

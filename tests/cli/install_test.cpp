// `cmake --install` of this build into a fresh prefix, then the installed keybake run from
// another directory: it finds its plugin where it was installed (prefix/lib/keybake), not
// in the build tree, and the docs are in prefix/share/doc/keybake.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/fixtures.h"

extern char** environ;

namespace kb {
namespace {

namespace fs = std::filesystem;

struct Ran {
    int code = -1;       // exit status; 128+signal when killed
    std::string output;  // stdout and stderr together
};

// `program` (an absolute path) with `args`, in working directory `cwd`, its stdout and stderr
// sent to `log`. No shell. DESTDIR is taken out of the environment: set by a CI job, it would
// send `cmake --install` elsewhere. Everything the child uses is made before fork().
Ran run_in(const std::string& cwd, const std::string& program, const std::vector<std::string>& args,
           const std::string& log) {
    std::vector<std::string> copy = args;
    std::string exe = program;
    std::vector<char*> argv{exe.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, "DESTDIR=", 8) != 0) envp.push_back(*e);
    envp.push_back(nullptr);
    pid_t pid = fork();
    if (pid == 0) {
        int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0 || chdir(cwd.c_str()) != 0) _exit(126);
        dup2(fd, 1);
        dup2(fd, 2);
        execve(exe.c_str(), argv.data(), envp.data());
        _exit(127);
    }
    Ran r;
    if (pid < 0) return r;
    int status = 0;
    waitpid(pid, &status, 0);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::error_code ec;
    if (fs::exists(log, ec)) r.output = test::read_file(log);
    return r;
}

// The first `name` on $PATH that is an executable file, or "".
std::string find_on_path(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "";
    size_t at = 0;
    while (at <= dirs.size()) {
        size_t end = dirs.find(':', at);
        if (end == std::string::npos) end = dirs.size();
        std::string dir = dirs.substr(at, end - at);
        if (!dir.empty()) {
            std::string candidate = dir + "/" + name;
            std::error_code ec;
            if (fs::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0)
                return candidate;
        }
        at = end + 1;
    }
    return "";
}

bool starts_with_bytes(const std::string& path, const std::string& magic) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return false;
    return test::read_file(path).compare(0, magic.size(), magic) == 0;
}

TEST(Install, InstalledBinaryRunsFromAnotherDirectoryWithItsPluginAndDocs) {
    const std::string cmake = find_on_path("cmake");
    if (cmake.empty()) GTEST_SKIP() << "cmake is not on the PATH: cannot run cmake --install";

    // scratch_dir is unique to this test process (its pid), so parallel runs do not collide.
    const std::string dir = test::scratch_dir("install");
    const std::string prefix = dir + "/prefix";
    const std::string elsewhere = dir + "/elsewhere";  // the working directory of every run
    const std::string poses = dir + "/poses";
    fs::create_directories(elsewhere);
    fs::create_directories(poses);

    // cmake --install only reads the build tree (and writes its install_manifest.txt there).
    Ran install = run_in(dir, cmake, {"--install", KEYBAKE_BINARY_DIR, "--prefix", prefix},
                         dir + "/install.log");
    ASSERT_EQ(install.code, 0) << install.output;

    const std::string keybake = prefix + "/bin/keybake";
    ASSERT_TRUE(fs::is_regular_file(keybake)) << install.output;
    EXPECT_EQ(access(keybake.c_str(), X_OK), 0) << keybake << " is not executable";
    const std::string docs = prefix + "/share/doc/keybake";
    EXPECT_TRUE(fs::is_regular_file(docs + "/README.md")) << install.output;
    EXPECT_TRUE(fs::is_regular_file(docs + "/usage.md")) << install.output;
    EXPECT_TRUE(fs::is_regular_file(docs + "/gltf.md")) << install.output;
#ifdef KEYBAKE_HAS_RENDER
    const std::string plugin = prefix + "/lib/keybake/keybake-render.so";
    EXPECT_TRUE(fs::is_regular_file(plugin)) << install.output;
    // render/plugin_loader.cpp looks beside the binary first, then in ../lib/keybake/. With
    // nothing beside the installed binary, a render that works has loaded the installed
    // plugin: the build tree's is beside the build's keybake, which is not this binary.
    EXPECT_FALSE(fs::exists(prefix + "/bin/keybake-render.so"));
#endif

    Ran version = run_in(elsewhere, keybake, {"--version"}, dir + "/version.log");
    EXPECT_EQ(version.code, 0) << version.output;
    EXPECT_EQ(version.output.rfind("keybake ", 0), 0u) << version.output;

    test::write_tetra_poses(poses);  // three small poses of a tetrahedron

    // Relative outputs: written in the working directory, the one the binary ran in.
    Ran bake =
        run_in(elsewhere, keybake, {"bake", poses, "-o", "anim.glb", "--quiet"}, dir + "/bake.log");
    EXPECT_EQ(bake.code, 0) << bake.output;
    EXPECT_TRUE(starts_with_bytes(elsewhere + "/anim.glb", "glTF")) << bake.output;

#ifdef KEYBAKE_HAS_RENDER
    Ran render = run_in(elsewhere, keybake,
                        {"render", poses, "-o", "still.png", "--pose", "0", "--width", "64",
                         "--height", "48", "--quiet"},
                        dir + "/render.log");
    EXPECT_EQ(render.code, 0) << render.output;
    EXPECT_TRUE(starts_with_bytes(elsewhere + "/still.png", "\x89PNG\r\n\x1a\n")) << render.output;
#endif

    if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace kb

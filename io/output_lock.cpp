#include "io/output_lock.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include "core/error.h"

namespace kb {

namespace fs = std::filesystem;

namespace {

// The output as an absolute, lexically normal path: "out/../out/f_%04d.ply" and
// "$PWD/out/f_%04d.ply" lock the same file. The directory part is resolved through symlinks
// where it exists.
std::string absolute_output(const std::string& output) {
    std::error_code ec;
    fs::path p = fs::absolute(output, ec);
    if (ec) p = output;
    fs::path dir = fs::weakly_canonical(p.parent_path(), ec);
    if (ec) dir = p.parent_path().lexically_normal();
    return (dir / p.filename()).lexically_normal().string();
}

// FNV-1a: a stable name for the lock file (std::hash may differ between builds).
std::string hex_hash(const std::string& text) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    char name[24];
    std::snprintf(name, sizeof name, "%016llx", (unsigned long long)h);
    return name;
}

}  // namespace

OutputLock::OutputLock(const std::string& output, int64_t first, int64_t last) {
    const std::string key = absolute_output(output);
    fs::path dir = fs::temp_directory_path() / "keybake-locks";
    std::error_code ec;
    fs::create_directories(dir, ec);
    fs::permissions(dir, fs::perms::all | fs::perms::sticky_bit, ec);  // shared, like /tmp
    path_ = (dir / (hex_hash(key) + ".lock")).string();
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0)
        throw OutputError(output + ": cannot create the lock file " + path_ + ": " +
                          std::strerror(errno));
    struct flock lock = {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;
    lock.l_start = off_t(first);
    lock.l_len = last == INT64_MAX ? 0 : off_t(last - first);  // 0: to the end of all offsets
    if (::fcntl(fd_, F_SETLK, &lock) == 0) return;
    int err = errno;
    struct flock holder = lock;
    std::string who = "another process", what = "this output";
    if (::fcntl(fd_, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK) {
        who = "another keybake (pid " + std::to_string(holder.l_pid) + ")";
        if (holder.l_start > 0 || holder.l_len > 0)  // a slice: say which frames it holds
            what = "frames " + std::to_string(holder.l_start) + ":" +
                   (holder.l_len > 0 ? std::to_string(holder.l_start + holder.l_len) : "") +
                   " of this output";
    }
    ::close(fd_);
    fd_ = -1;
    if (err != EACCES && err != EAGAIN)
        throw OutputError(output + ": cannot lock " + path_ + ": " + std::strerror(err));
    throw OutputError(output + ": " + who + " is writing " + what +
                      " now; wait for it to finish, or write elsewhere");
}

OutputLock::~OutputLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (removing it would race)
}

}  // namespace kb

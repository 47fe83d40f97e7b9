#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace kb {

namespace {
// Writes of this much or more go straight to the file; smaller ones are gathered to it. Small
// enough that first touching it costs little (64 faults; 1 MiB took 256, ~4 ms on a VM), and
// under the 512 KiB from which keybake's operator new gives a block its own huge-page mapping
// (cli/huge_pages.cpp): one buffer per file, so per frame, comes from the heap.
constexpr size_t kBufferSize = size_t(256) << 10;

mode_t default_file_mode() {
    mode_t mask = umask(0);
    umask(mask);
    return 0666 & ~mask;
}
}  // namespace

void create_directories(const std::string& dir) {
    if (dir.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw OutputError(dir + ": cannot create directory: " + ec.message());
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    std::filesystem::path p(path_);
    std::string dir = p.parent_path().string();
    create_directories(dir);
    temp_ =
        (dir.empty() ? std::string() : dir + "/") + "." + p.filename().string() + ".kbtmp-XXXXXX";
    fd_ = mkostemp(temp_.data(), O_CLOEXEC);
    if (fd_ < 0) {
        int e = errno;
        temp_.clear();
        throw OutputError(path_ + ": cannot create file: " + std::strerror(e));
    }
    fchmod(fd_, default_file_mode());
    buffer_.reserve(kBufferSize);
}

AtomicFile::~AtomicFile() {
    join_sync();
    if (fd_ >= 0) close(fd_);
    if (!temp_.empty()) unlink(temp_.c_str());
}

void AtomicFile::fail(const char* what) {
    int e = errno;
    throw OutputError(path_ + ": " + what + ": " + std::strerror(e));
}

void AtomicFile::write_all(const char* p, size_t left) {
    unsynced_ += left;
    while (left > 0) {
        ssize_t n = ::write(fd_, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail("write failed");
        p += n;
        left -= size_t(n);
    }
    if (sync_every_ > 0 && unsynced_ >= sync_every_) {
        unsynced_ = 0;
        sync_behind();
    }
}

void AtomicFile::flush() {
    write_all(buffer_.data(), buffer_.size());
    buffer_.clear();
}

void AtomicFile::flush_and_release() {
    flush();
    std::string().swap(buffer_);
}

void AtomicFile::start_writeback() {
#ifdef SYNC_FILE_RANGE_WRITE
    if (fd_ >= 0) sync_file_range(fd_, 0, 0, SYNC_FILE_RANGE_WRITE);
#endif
}

void AtomicFile::sync_behind() {
    if (fd_ < 0) return;
    if (syncing_.load(std::memory_order_acquire) || sync_error_ != 0) {
        start_writeback();
        return;
    }
    join_sync();
    syncing_.store(true);
    try {
        syncer_ = std::thread([this, fd = fd_] {
            if (fdatasync(fd) != 0) sync_error_ = errno;
            syncing_.store(false, std::memory_order_release);
        });
    } catch (const std::system_error&) {  // no thread to be had: the disk is only started
        syncing_.store(false);
        start_writeback();
    }
}

void AtomicFile::join_sync() {
    if (syncer_.joinable()) syncer_.join();
}

void AtomicFile::write(const void* data, size_t size) {
    if (buffer_.size() + size <= kBufferSize) {
        buffer_.append(static_cast<const char*>(data), size);
        return;
    }
    flush();
    if (size < kBufferSize) {
        buffer_.append(static_cast<const char*>(data), size);
        return;
    }
    write_all(static_cast<const char*>(data), size);  // large writes skip the buffer
}

void AtomicFile::append(AtomicFile& source, size_t size) {
    source.flush();
    flush();
    off_t from = 0;
    while (size > 0) {
        ssize_t n = copy_file_range(source.fd_, &from, fd_, nullptr, size, 0);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EXDEV || errno == ENOSYS || errno == EINVAL || errno == EOPNOTSUPP ||
                      errno == EPERM)) {
            return copy_buffered(source, size_t(from), size);  // kernel or filesystem without it
        }
        if (n < 0) fail("write failed");
        if (n == 0) {
            errno = EIO;  // the source is shorter than its caller wrote
            fail("short copy");
        }
        size -= size_t(n);
    }
}

bool AtomicFile::insert_front(std::string_view bytes) {
#ifdef FALLOC_FL_INSERT_RANGE
    flush();
    if (bytes.empty()) return true;
    if (fallocate(fd_, FALLOC_FL_INSERT_RANGE, 0, off_t(bytes.size())) != 0) return false;
    for (size_t at = 0; at < bytes.size();) {
        ssize_t n = pwrite(fd_, bytes.data() + at, bytes.size() - at, off_t(at));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail("write failed");
        at += size_t(n);
    }
    return true;
#else
    (void)bytes;
    return false;
#endif
}

void AtomicFile::copy_buffered(AtomicFile& source, size_t offset, size_t size) {
    std::string block(std::min(size, kBufferSize), '\0');
    while (size > 0) {
        ssize_t n = pread(source.fd_, block.data(), std::min(size, block.size()), off_t(offset));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) source.fail("read failed");
        if (n == 0) {
            errno = EIO;
            fail("short copy");
        }
        write_all(block.data(), size_t(n));
        offset += size_t(n);
        size -= size_t(n);
    }
}

void AtomicFile::commit(const std::function<void()>& before_rename) {
    sync_every_ = 0;  // the fsync below makes the rest durable
    flush();
    // A background sync's error is reported here: the kernel reports a writeback error once
    // per open file, so the fsync below might not see it again.
    join_sync();
    if (sync_error_ != 0) {
        errno = sync_error_;
        fail("fsync failed");
    }
    if (fsync(fd_) != 0) fail("fsync failed");
    if (close(fd_) != 0) {
        fd_ = -1;
        fail("close failed");
    }
    fd_ = -1;
    if (before_rename) before_rename();
    if (rename(temp_.c_str(), path_.c_str()) != 0) fail("rename failed");
    temp_.clear();
}

}  // namespace kb

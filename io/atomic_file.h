#pragma once
// Output files appear complete or not at all: data goes to a temporary file in the target
// directory, which is flushed, fsynced and renamed over the final name on commit(). A file
// destroyed before commit() removes its temporary, so a failed run leaves no partial file
// and never clobbers a previous good output.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <thread>

namespace kb {

class AtomicFile {
public:
    // Creates missing parent directories. Throws OutputError naming `path`.
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Buffered; large writes go straight through. Throws OutputError (disk full, ...).
    void write(const void* data, size_t size);
    void write(std::string_view s) { write(s.data(), s.size()); }
    // Hands everything written so far to the kernel (the slow fsync can then run on
    // another thread while the caller writes the next file). Throws OutputError.
    void flush();
    // flush(), and lets go of the write buffer: a file that then waits for its commit holds
    // only its descriptor. Writing after it still works (a new buffer grows).
    void flush_and_release();
    // Asks the kernel to start writing the flushed bytes to disk now, without waiting, so the
    // fsync of commit() has less left to do. Advisory: never fails.
    void start_writeback();
    // From now on, each time another `bytes` have been handed to the kernel, makes what is
    // there durable on a helper thread (fdatasync) while the writer goes on, when no such
    // sync is running (else as start_writeback): for a large file written over a while,
    // the disk's cache flush then overlaps the writing instead of all of it waiting in
    // commit(). A failed sync is commit()'s error. 0: never (the default).
    void sync_every(size_t bytes) { sync_every_ = bytes; }
    // Flushes, fsyncs, renames into place. Throws OutputError. `before_rename`, when set, is
    // called once the bytes are durable: what it throws leaves the file unnamed (the
    // destructor removes it).
    void commit(const std::function<void()>& before_rename = {});
    // Appends the first `size` bytes written to `source` (flushed first), copied by the
    // kernel (copy_file_range) where it can, else through a buffer. A file never committed
    // is a scratch file this way: the glTF writer streams a .glb's binary chunk to one,
    // then copies it behind the JSON, which it can only write once the chunk is known.
    // Throws OutputError.
    void append(AtomicFile& source, size_t size);
    // Puts `bytes` before everything written so far, without copying it: the filesystem
    // shifts the file's blocks (fallocate FALLOC_FL_INSERT_RANGE; ext4 and XFS have it).
    // `bytes` must be a whole number of the filesystem's blocks (4096 bytes is on ext4 and
    // XFS). False, the file unchanged, where the filesystem or the kernel cannot; throws
    // OutputError when writing the bytes into the inserted range fails.
    bool insert_front(std::string_view bytes);

    const std::string& path() const { return path_; }
    const std::string& temp_path() const { return temp_; }

private:
    void write_all(const char* data, size_t size);
    void copy_buffered(AtomicFile& source, size_t offset, size_t size);
    [[noreturn]] void fail(const char* what);

    void sync_behind();
    void join_sync();

    std::string path_, temp_;
    int fd_ = -1;
    std::string buffer_;
    size_t sync_every_ = 0, unsynced_ = 0;  // sync_every(), and bytes written since
    std::thread syncer_;                    // sync_behind's, at most one at a time
    std::atomic<bool> syncing_{false};      // set while it runs
    int sync_error_ = 0;                    // its errno when it failed (read after the join)
};

// Creates `dir` and its parents (no-op when it exists). Throws OutputError.
void create_directories(const std::string& dir);

}  // namespace kb

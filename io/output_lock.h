#pragma once
// One run per output at a time: an advisory lock (fcntl) taken before anything is written
// and held until the process ends, so a second bake or render to the same output fails at
// once instead of mixing its frames with the first one's.
#include <cstdint>
#include <string>

namespace kb {

class OutputLock {
public:
    // Locks `output` (a file, or a frame pattern such as out/f_%04d.ply): the lock file is
    // $TMPDIR/keybake-locks/<hash of the absolute output path>, so no file appears beside the
    // outputs and a missing output directory is not created. Throws OutputError (exit 1)
    // naming the holder's pid when another process holds it.
    //
    // Frames first <= f < last of a frame pattern lock only bytes [first, last) of the lock
    // file (fcntl record locks), so slices of one bake (--frames A:B, a farm's array tasks on
    // one node) run side by side while two runs whose frames overlap do not. last ==
    // INT64_MAX: every frame from first on; a single-file output locks all of it.
    explicit OutputLock(const std::string& output, int64_t first = 0, int64_t last = INT64_MAX);
    ~OutputLock();
    OutputLock(const OutputLock&) = delete;
    OutputLock& operator=(const OutputLock&) = delete;

    const std::string& path() const { return path_; }  // the lock file

private:
    int fd_ = -1;
    std::string path_;
};

}  // namespace kb

#pragma once
// One run per output at a time: an advisory lock (fcntl) taken before anything is written
// and held until the process ends, so a second bake or render to the same output fails at
// once instead of mixing its frames with the first one's.
#include <string>

namespace kb {

class OutputLock {
public:
    // Locks `output` (a file, or a frame pattern such as out/f_%04d.ply): the lock file is
    // $TMPDIR/keybake-locks/<hash of the absolute output path>, so no file appears beside the
    // outputs and a missing output directory is not created. Throws OutputError (exit 1)
    // naming the holder's pid when another process holds it.
    explicit OutputLock(const std::string& output);
    ~OutputLock();
    OutputLock(const OutputLock&) = delete;
    OutputLock& operator=(const OutputLock&) = delete;

    const std::string& path() const { return path_; }  // the lock file

private:
    int fd_ = -1;
    std::string path_;
};

}  // namespace kb

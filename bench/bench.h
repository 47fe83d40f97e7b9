#pragma once
// keybake bench: each measurement is a pair — keybake's figure and the machine's own limit
// for the same work (memory bandwidth, disk write speed) — measured back to back in one
// process, so the ratio means something on a shared machine whose absolute speed moves.
#include <string>
#include <vector>

namespace kb {

class ThreadPool;

struct BenchRow {
    std::string name;        // "blend m=2M bezier2"
    double value = 0;        // keybake's figure
    std::string unit;        // "GB/s", "MB/s", "s", "frames/s"
    double limit = 0;        // the machine's limit (or a peer) for the same work, 0 if none
    std::string limit_name;  // "STREAM triad"
    double target = 0;       // value / limit to reach (docs/performance.md#targets), 0 if none
    std::string note;
    double ratio() const { return limit > 0 ? value / limit : 0; }
};

struct BenchOptions {
    bool quick = false;
    std::string dir;  // scratch directory for the disk and glTF benchmarks (removed after)
};

// Blend GB/s (bytes the blend must read and write) against a STREAM triad of the same
// array size and threads, for m = 20k, 200k, 2M (and 10M unless quick).
void bench_blend(ThreadPool& pool, const BenchOptions& options, std::vector<BenchRow>& rows);

// The CUDA blend kernel's GB/s against a device-to-device copy of the same bytes, for the
// same sizes, when the binary has CUDA and a device answers; otherwise one row saying why not.
void bench_cuda(const BenchOptions& options, std::vector<BenchRow>& rows);

// Per-frame binary PLY MB/s against a plain sequential write (fdatasync) of the same bytes
// in the same directory; glTF bake seconds for 11 poses x 200k vertices, parse included;
// a streamed .glb bake of 5 poses x 232k vertices against its I/O floor (reading the inputs,
// writing and fsyncing as many bytes as the .glb).
void bench_files(ThreadPool& pool, const BenchOptions& options, std::vector<BenchRow>& rows);

// The keyframe window: a 10-frame slice's time and peak RSS at 100 keyframes against 10, and
// the peak RSS of 1000 keyframes baked whole against the window's bound. Each bake runs as a
// child `keybake bake` (this binary).
void bench_window(const BenchOptions& options, std::vector<BenchRow>& rows);

// Render frames/s at 1280x720 for ~40k and ~400k triangles, PNG included, against a bare
// OSMesa draw-and-read loop of the same triangles, and PNG encoding alone (through the
// renderer plugin); one row saying why not when the renderer is missing.
void bench_render(ThreadPool& pool, const BenchOptions& options, std::vector<BenchRow>& rows);

}  // namespace kb

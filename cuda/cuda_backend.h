#pragma once
// The CUDA backend (docs/cuda.md): keyframes uploaded once and resident on device 0 (a
// streamed set's: the bake loop's window, as a ring of device buffers), one
// blend kernel per frame (one thread per vertex), frames copied back on two streams, straight
// into the caller's pinned frame buffers (use_frame_buffers) or through pinned staging
// buffers. No CUDA header is needed to use it.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/backend.h"
#include "core/error.h"
#include "core/pose_set.h"

namespace kb {

// The number of CUDA devices, or 0 with `reason` set ("no NVIDIA driver found ...") on any
// error. cudaGetDeviceCount is the first CUDA call it makes; it never throws, and returns
// quickly on a machine without a driver.
int cuda_device_count(std::string* reason);

// Device 0, checked as far as a bake needs: counted, a context created, and the blend
// kernel has code it can run.
struct CudaDeviceStatus {
    bool usable = false;
    std::string name;    // "cuda:0 NVIDIA H100 80GB HBM3" when usable
    std::string reason;  // why not, when not usable
};
CudaDeviceStatus probe_cuda_device();

// Threads per block: a multiple of 32 in [32, 1024]. Returns "" when valid, else why not.
std::string cuda_block_problem(int block);

struct CudaOptions {
    int block = 256;  // threads per block (see cuda_block_problem)
    // Device memory the backend may use, bytes; 0: what the device has free. The
    // environment variable KEYBAKE_CUDA_MEMORY_LIMIT_MIB lowers it (to test the fallback).
    size_t memory_limit = 0;
    // Vertices per copy-back chunk: chunks alternate between the two streams, so one
    // chunk's copy overlaps the next one's kernel and the host's copy of the previous one.
    size_t chunk_vertices = size_t(1) << 19;
    // A streamed set: the most keyframes its window holds at once (the scheme's support and
    // the one read ahead), which must fit in device memory before the first frame; 0: 5,
    // the most for the local schemes.
    size_t window_keys = 0;
    // Tests: each keyframe upload of a streamed set waits this long on the copy stream
    // first, so that a blend that does not wait for its keys' uploads reads stale buffers.
    unsigned upload_delay_us = 0;
    // Tests: the negative control of upload_delay_us. The blend does not wait for its keys'
    // uploads, so with late uploads its frames must differ; if they do not, the uploads were
    // synchronous and a blend's wait cannot be seen (docs/cuda.md#the-keyframe-ring).
    bool skip_upload_wait = false;
};

// What crossed the bus, for tests and the benchmark (keyframes go down once:
// docs/cuda.md#data-movement).
struct CudaTransfers {
    uint64_t keyframe_bytes = 0;    // host -> device, keyframe arrays (in the constructor, or
                                    // for a streamed set as each enters the window)
    uint64_t keyframe_copies = 0;   // number of those copies
    uint64_t frame_bytes_down = 0;  // host -> device per blend: weights (kernel parameters
                                    // or, past 4 keys, a weight + pointer array)
    uint64_t frame_bytes_up = 0;    // device -> host: the blended frames (and normals)
    uint64_t frames = 0;            // blend calls
    uint64_t direct_frames = 0;     // of those, copied straight into pinned caller buffers
    uint64_t topology_bytes = 0;    // host -> device, triangles and vertex lists (once)
    uint64_t ring_peak = 0;         // a streamed set: most keyframes on the device at once
};

// Thrown when the poses (or the triangles for normals) do not fit in device memory.
struct CudaMemoryError : UnavailableError {
    using UnavailableError::UnavailableError;
};

class CudaBackend final : public Backend {
public:
    // Uploads every keyframe (and colour array) of a held `poses` to device 0 (a streamed
    // set's keyframes are uploaded as they enter the bake loop's window). Throws
    // CudaMemoryError when they do not fit, UnavailableError when no device is usable,
    // std::runtime_error naming the call on any other CUDA failure. `poses` is read only
    // here: the backend keeps its own device copy.
    CudaBackend(const PoseSet& poses, const CudaOptions& options = {});
    ~CudaBackend() override;
    CudaBackend(const CudaBackend&) = delete;
    CudaBackend& operator=(const CudaBackend&) = delete;

    std::string name() const override;
    void blend(const std::vector<KeyWeight>& weights, float* positions, float* colors) override;
    // Pins the caller's frame buffers (cudaHostRegister): a frame blended into one of them is
    // copied back straight into it, chunk by chunk, with no staging copy on the host. A
    // buffer that cannot be pinned is used through the staging buffers as before.
    void use_frame_buffers(const std::vector<HostBuffer>& buffers) override;
    // A streamed set (docs/cuda.md#the-keyframe-ring): only the window's keyframes are on
    // the device, each uploaded on a copy stream when it enters (overlapping the blends of
    // the frames before it) into a buffer of the ring, which it gives back when it leaves.
    void use_keys(const KeyFrames* keys) override;
    void key_entered(size_t k) override;
    void key_left(size_t k) override;

    // Uploads the triangles (#T by 3 indices, as from core/triangulate.h) and their
    // vertex -> triangle lists, once, for blend_with_normals.
    void set_triangles(const std::vector<uint32_t>& triangles);
    // blend(), then the frame's area-weighted vertex normals (#V by 3) computed on the device
    // as core/normals.h does on the CPU. Needs set_triangles.
    void blend_with_normals(const std::vector<KeyWeight>& weights, float* positions, float* colors,
                            float* normals);

    CudaTransfers transfers() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace kb

// The CUDA backend's host side: device buffers, the two streams, pinned copy-back buffers.
//
// Per frame: the weights go down as kernel parameters (past 4 keys, one small copy of
// weights and key pointers), the blend kernel runs on chunks of vertices that alternate
// between two streams, and each chunk is copied back while the next one computes: straight
// into the caller's frame when it is one of the buffers use_frame_buffers pinned (the bake
// loop's), else into one of two pinned staging buffers, from which the host copies chunk
// c - 1 into the caller's frame while the GPU computes and copies chunk c.
#include <cuda_runtime_api.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "cuda/cuda_backend.h"
#include "cuda/kernels.h"

namespace kb {

namespace {

std::string error_text(cudaError_t e) {
    return std::string(cudaGetErrorName(e)) + ": " + cudaGetErrorString(e);
}

// Every CUDA call goes through this: a failure throws, naming the call.
void check(cudaError_t e, const std::string& what) {
    if (e != cudaSuccess)
        throw std::runtime_error("CUDA: " + what + " failed (" + error_text(e) + ")");
}

std::string mib(size_t bytes) {
    return std::to_string((bytes + (1 << 20) - 1) >> 20) + " MiB";
}

// The keyframes a streamed set's ring is sized for when checking the device has room: the
// widest local support (4, catmull-rom and bspline) and the one read ahead.
constexpr size_t kRingKeys = 5;

// Device memory kept free for the runtime and other processes.
constexpr size_t kReserveBytes = size_t(64) << 20;

}  // namespace

struct CudaBackend::Impl {
    std::string name;
    CudaOptions options;
    size_t vertices = 0;
    size_t chunk = 1;  // vertices per copy-back chunk
    bool blend_colors = false;
    std::vector<float*> positions, colors;  // device, one array per keyframe (or null)

    // A streamed set: the ring. Only the keyframes in the bake loop's window are on the
    // device; one entering takes a free buffer and is uploaded on copy_stream while the
    // blends of the frames before it run; one leaving gives its buffer back.
    bool streamed = false;
    const KeyFrames* window = nullptr;
    cudaStream_t copy_stream = nullptr;
    std::vector<cudaEvent_t> uploaded;                // per keyframe in the ring
    std::vector<float*> free_positions, free_colors;  // ring buffers holding no keyframe
    size_t on_device = 0;                             // keyframes in the ring now
    float* out_positions = nullptr;                   // device, the blended frame
    float* out_colors = nullptr;
    cudaStream_t streams[2] = {nullptr, nullptr};
    cudaEvent_t chunk_done[2] = {nullptr, nullptr};
    cudaEvent_t inputs_ready = nullptr;
    float* pinned[2] = {nullptr, nullptr};  // host, chunk * 4 floats each

    // Past kMaxFixedKeys keys: [position pointers | colour pointers | weights], one copy down.
    void* pinned_args = nullptr;
    void* device_args = nullptr;
    size_t args_bytes = 0;

    // Normals (set_triangles).
    size_t triangle_count = 0;
    uint32_t *triangles = nullptr, *vertex_offsets = nullptr, *vertex_triangles = nullptr;
    float *face_normals = nullptr, *normals = nullptr;

    CudaTransfers transfers;
    std::vector<void*> device_blocks, host_blocks;
    std::vector<HostBuffer> registered;  // caller buffers pinned by use_frame_buffers

    ~Impl() {
        // Nothing in flight may write into memory that is about to go away.
        for (cudaStream_t s : streams)
            if (s) cudaStreamSynchronize(s);
        if (copy_stream) cudaStreamSynchronize(copy_stream);
        for (cudaEvent_t e : uploaded)
            if (e) cudaEventDestroy(e);
        if (copy_stream) cudaStreamDestroy(copy_stream);
        unregister_buffers();
        for (void* p : device_blocks) cudaFree(p);
        for (void* p : host_blocks) cudaFreeHost(p);
        for (cudaEvent_t e : chunk_done)
            if (e) cudaEventDestroy(e);
        if (inputs_ready) cudaEventDestroy(inputs_ready);
        for (cudaStream_t s : streams)
            if (s) cudaStreamDestroy(s);
        cudaGetLastError();
    }

    template <class T>
    T* device_alloc(size_t count, const char* what) {
        if (count == 0) return nullptr;
        void* p = nullptr;
        cudaError_t e = cudaMalloc(&p, count * sizeof(T));
        if (e == cudaErrorMemoryAllocation) {
            cudaGetLastError();
            throw CudaMemoryError("cannot allocate " + mib(count * sizeof(T)) + " on " + name +
                                  " for " + what + " (out of device memory)");
        }
        check(e, std::string("cudaMalloc (") + what + ")");
        device_blocks.push_back(p);
        return static_cast<T*>(p);
    }

    void* pinned_alloc(size_t bytes) {
        void* p = nullptr;
        cudaError_t e = cudaMallocHost(&p, std::max<size_t>(bytes, 16));
        if (e == cudaErrorMemoryAllocation) {
            cudaGetLastError();
            throw CudaMemoryError("cannot allocate " + mib(bytes) +
                                  " of pinned host memory for copying frames back");
        }
        check(e, "cudaMallocHost (copy buffers)");
        host_blocks.push_back(p);
        return p;
    }

    // Device memory this backend may still use.
    size_t available_bytes() {
        size_t free = 0, total = 0;
        check(cudaMemGetInfo(&free, &total), "cudaMemGetInfo");
        size_t limit = free > kReserveBytes ? free - kReserveBytes : 0;
        if (options.memory_limit > 0) limit = std::min(limit, options.memory_limit);
        if (const char* env = std::getenv("KEYBAKE_CUDA_MEMORY_LIMIT_MIB"); env && *env)
            limit = std::min(limit, size_t(std::strtoull(env, nullptr, 10)) << 20);
        return limit;
    }

    void unregister_buffers() {
        for (const HostBuffer& b : registered) cudaHostUnregister(b.data);
        registered.clear();
        cudaGetLastError();
    }

    // True when [p, p + floats) lies in a pinned caller buffer.
    bool pinned_by_caller(const float* p, size_t floats) const {
        for (const HostBuffer& b : registered)
            if (p >= b.data && p + floats <= b.data + b.floats) return true;
        return false;
    }

    void upload(float* device, std::span<const float> host) {
        check(cudaMemcpy(device, host.data(), host.size() * sizeof(float), cudaMemcpyHostToDevice),
              "uploading a keyframe (cudaMemcpy)");
        transfers.keyframe_bytes += host.size() * sizeof(float);
        transfers.keyframe_copies += 1;
    }

    // Runs `launch(first, count, stream)` on each chunk of vertices (alternating streams;
    // stream 1 first waits for whatever stream 0 was given before) and copies the chunks of
    // `device_out` (#V by C) back into `host_out`.
    template <class Launch>
    void run_chunks(int C, const float* device_out, float* host_out, Launch&& launch,
                    const char* kernel) {
        if (vertices == 0) return;
        check(cudaEventRecord(inputs_ready, streams[0]), "cudaEventRecord");
        check(cudaStreamWaitEvent(streams[1], inputs_ready, 0), "cudaStreamWaitEvent");
        const size_t chunks = (vertices + chunk - 1) / chunk;
        // Pinned by the caller: every chunk goes straight into host_out, and the host only
        // waits for the last chunk of each stream. Else chunk c - 1 is copied out of its
        // staging buffer while chunk c computes, before that buffer is used again.
        const bool direct = pinned_by_caller(host_out, vertices * size_t(C));
        auto finish = [&](size_t c) {
            int s = int(c & 1);
            size_t first = c * chunk, n = std::min(chunk, vertices - first);
            check(cudaEventSynchronize(chunk_done[s]),
                  std::string(kernel) + " or its copy back to the host");
            if (!direct) std::memcpy(host_out + C * first, pinned[s], n * C * sizeof(float));
        };
        try {
            for (size_t c = 0; c < chunks; ++c) {
                int s = int(c & 1);
                size_t first = c * chunk, n = std::min(chunk, vertices - first);
                float* to = direct ? host_out + C * first : pinned[s];
                check(launch(first, n, streams[s]), std::string("launching ") + kernel);
                check(cudaMemcpyAsync(to, device_out + C * first, n * C * sizeof(float),
                                      cudaMemcpyDeviceToHost, streams[s]),
                      "copying a frame back (cudaMemcpyAsync)");
                check(cudaEventRecord(chunk_done[s], streams[s]), "cudaEventRecord");
                if (c > 0 && !direct) finish(c - 1);
            }
            if (direct && chunks > 1) finish(chunks - 2);  // the other stream's last chunk
            finish(chunks - 1);
        } catch (...) {
            for (cudaStream_t st : streams) cudaStreamSynchronize(st);
            cudaGetLastError();
            throw;
        }
        transfers.frame_bytes_up += vertices * C * sizeof(float);
        if (direct && C == 3) transfers.direct_frames += 1;
    }

    void blend_fixed(const std::vector<KeyWeight>& weights, const std::vector<float*>& keys, int C,
                     float* device_out, float* host_out) {
        cuda::FixedKeys fixed = {};
        fixed.count = int(weights.size());
        for (size_t j = 0; j < weights.size(); ++j) {
            fixed.keys[j] = keys[weights[j].key];
            fixed.weights[j] = float(weights[j].weight);  // as the CPU backend rounds them
        }
        transfers.frame_bytes_down += sizeof fixed;
        int block = options.block;
        run_chunks(
            C, device_out, host_out,
            [&](size_t first, size_t n, cudaStream_t s) {
                return cuda::launch_blend_fixed(fixed, C, first, n, device_out, block, s);
            },
            cuda::blend_fixed_kernel_name(fixed.count, C));
    }

    void blend_any(const std::vector<KeyWeight>& weights, float* host_positions,
                   float* host_colors) {
        const size_t count = weights.size();
        auto* host_ptrs = static_cast<const float**>(pinned_args);
        auto* host_weights = reinterpret_cast<float*>(host_ptrs + 2 * count);
        for (size_t j = 0; j < count; ++j) {
            host_ptrs[j] = positions[weights[j].key];
            host_ptrs[count + j] = blend_colors ? colors[weights[j].key] : nullptr;
            host_weights[j] = float(weights[j].weight);
        }
        size_t bytes = count * (2 * sizeof(float*) + sizeof(float));
        check(cudaMemcpyAsync(device_args, pinned_args, bytes, cudaMemcpyHostToDevice, streams[0]),
              "sending the weights (cudaMemcpyAsync)");
        transfers.frame_bytes_down += bytes;
        auto* device_ptrs = static_cast<const float* const*>(device_args);
        auto* device_weights = reinterpret_cast<const float*>(device_ptrs + 2 * count);
        int block = options.block, n_keys = int(count);
        auto run = [&](int C, const float* const* keys, float* device_out, float* host_out) {
            run_chunks(
                C, device_out, host_out,
                [&](size_t first, size_t n, cudaStream_t s) {
                    return cuda::launch_blend_any(keys, device_weights, n_keys, C, first, n,
                                                  device_out, block, s);
                },
                C == 3 ? "blend_any_kernel<3>" : "blend_any_kernel<4>");
        };
        run(3, device_ptrs, out_positions, host_positions);
        if (host_colors && blend_colors) run(4, device_ptrs + count, out_colors, host_colors);
    }
};

CudaBackend::CudaBackend(const PoseSet& poses, const CudaOptions& options)
    : impl_(std::make_unique<Impl>()) {
    Impl& d = *impl_;
    d.options = options;
    if (std::string problem = cuda_block_problem(options.block); !problem.empty())
        throw InputError("--cuda-block " + problem);
    CudaDeviceStatus device = probe_cuda_device();
    if (!device.usable) throw UnavailableError("no usable CUDA device: " + device.reason);
    d.name = device.name;
    check(cudaSetDevice(0), "cudaSetDevice");

    d.vertices = poses.vertex_count();
    d.blend_colors = poses.blends_colors();
    const size_t p = poses.keyframe_count();
    const size_t m = d.vertices;
    d.chunk = std::max<size_t>(1, std::min(options.chunk_vertices, m));
    d.args_bytes = p * (2 * sizeof(float*) + sizeof(float));

    // A streamed set holds a window of keyframes, at most kRingKeys for the local schemes
    // (the global bezier holds them all, and the ring grows to them as they enter): what
    // must fit is what the window will hold, so that a set that cannot is refused here, where
    // --device auto falls back to the CPU, not during the bake.
    d.streamed = poses.streamed();
    const size_t window = options.window_keys ? options.window_keys : kRingKeys;
    const size_t resident = d.streamed ? std::min(p, window) : p;
    size_t needed = resident * m * 3 * sizeof(float) + m * 3 * sizeof(float) + d.args_bytes;
    if (d.blend_colors) needed += resident * m * 4 * sizeof(float) + m * 4 * sizeof(float);
    size_t available = d.available_bytes();
    if (needed > available)
        throw CudaMemoryError("the " + std::to_string(resident) + (d.streamed ? " resident" : "") +
                              " poses of " + std::to_string(m) + " vertices need " + mib(needed) +
                              " of device memory and " + d.name + " has " + mib(available) +
                              " available: they do not fit");

    if (d.streamed) {
        d.positions.assign(p, nullptr);
        if (d.blend_colors) d.colors.assign(p, nullptr);
        d.uploaded.assign(p, nullptr);
        check(cudaStreamCreateWithFlags(&d.copy_stream, cudaStreamNonBlocking), "cudaStreamCreate");
    } else {
        for (size_t k = 0; k < p; ++k) {
            d.positions.push_back(d.device_alloc<float>(3 * m, "keyframe positions"));
            d.upload(d.positions.back(), poses.positions[k]);
        }
        if (d.blend_colors)
            for (size_t k = 0; k < p; ++k) {
                d.colors.push_back(d.device_alloc<float>(4 * m, "keyframe colours"));
                d.upload(d.colors.back(), poses.colors[k]);
            }
    }
    d.out_positions = d.device_alloc<float>(3 * m, "the blended frame");
    if (d.blend_colors) d.out_colors = d.device_alloc<float>(4 * m, "the blended colours");
    d.device_args = d.device_alloc<char>(d.args_bytes, "the weights");

    for (int s = 0; s < 2; ++s) {
        check(cudaStreamCreateWithFlags(&d.streams[s], cudaStreamNonBlocking), "cudaStreamCreate");
        check(cudaEventCreateWithFlags(&d.chunk_done[s], cudaEventDisableTiming),
              "cudaEventCreate");
        d.pinned[s] = static_cast<float*>(d.pinned_alloc(d.chunk * 4 * sizeof(float)));
    }
    check(cudaEventCreateWithFlags(&d.inputs_ready, cudaEventDisableTiming), "cudaEventCreate");
    d.pinned_args = d.pinned_alloc(d.args_bytes);
    // cudaMemcpy from pageable memory may return before its DMA has landed, and the kernels
    // run on non-blocking streams, which do not wait for the legacy default stream: every
    // upload must be complete before the first launch.
    check(cudaDeviceSynchronize(), "waiting for the keyframe uploads (cudaDeviceSynchronize)");
}

CudaBackend::~CudaBackend() = default;

std::string CudaBackend::name() const {
    return impl_->name;
}

void CudaBackend::blend(const std::vector<KeyWeight>& weights, float* positions, float* colors) {
    Impl& d = *impl_;
    if (weights.size() > d.positions.size())  // pinned_args holds one entry per keyframe
        throw std::invalid_argument("CudaBackend::blend: " + std::to_string(weights.size()) +
                                    " weights for " + std::to_string(d.positions.size()) +
                                    " keyframes");
    for (const KeyWeight& kw : weights)
        if (kw.key >= d.positions.size())
            throw std::out_of_range("CudaBackend::blend: keyframe " + std::to_string(kw.key) +
                                    " of " + std::to_string(d.positions.size()));
    if (d.streamed)
        for (const KeyWeight& kw : weights)
            if (!d.positions[kw.key])
                throw std::logic_error("CudaBackend::blend: keyframe " + std::to_string(kw.key) +
                                       " is not in the window (key_entered)");
    d.transfers.frames += 1;
    if (weights.empty()) {  // the empty sum, as the CPU backend computes it
        std::fill(positions, positions + 3 * d.vertices, 0.0f);
        if (colors && d.blend_colors) std::fill(colors, colors + 4 * d.vertices, 0.0f);
        return;
    }
    check(cudaSetDevice(0), "cudaSetDevice");
    // A ring keyframe's upload (on the copy stream) completes before the kernels read it.
    if (d.streamed && !d.options.skip_upload_wait)
        for (const KeyWeight& kw : weights)
            check(cudaStreamWaitEvent(d.streams[0], d.uploaded[kw.key], 0), "cudaStreamWaitEvent");
    if (weights.size() > size_t(kMaxFixedKeys)) return d.blend_any(weights, positions, colors);
    d.blend_fixed(weights, d.positions, 3, d.out_positions, positions);
    if (colors && d.blend_colors) d.blend_fixed(weights, d.colors, 4, d.out_colors, colors);
}

void CudaBackend::use_keys(const KeyFrames* keys) {
    impl_->window = keys;
}

void CudaBackend::key_entered(size_t k) {
    Impl& d = *impl_;
    if (!d.streamed) return;  // a held set is on the device already
    if (!d.window) throw std::logic_error("CudaBackend::key_entered without use_keys");
    if (k >= d.positions.size() || d.positions[k])
        throw std::logic_error("CudaBackend::key_entered: keyframe " + std::to_string(k));
    check(cudaSetDevice(0), "cudaSetDevice");
    const size_t m = d.vertices;
    auto take = [&d](std::vector<float*>& free, size_t floats, const char* what) {
        if (free.empty()) return d.device_alloc<float>(floats, what);
        float* b = free.back();
        free.pop_back();
        return b;
    };
    auto send = [&d](float* to, const float* from, size_t floats) {
        check(cudaMemcpyAsync(to, from, floats * sizeof(float), cudaMemcpyHostToDevice,
                              d.copy_stream),
              "uploading a keyframe (cudaMemcpyAsync)");
        d.transfers.keyframe_bytes += floats * sizeof(float);
        d.transfers.keyframe_copies += 1;
    };
    // The key is the ring's only once all of it is under way: a failure half way gives its
    // buffers back (nothing copying into them any more) and leaves it not on the device.
    float* positions = take(d.free_positions, 3 * m, "keyframe positions");
    float* colors = nullptr;
    cudaEvent_t uploaded = nullptr;
    try {
        if (d.options.upload_delay_us)
            check(cuda::launch_delay(d.options.upload_delay_us, d.copy_stream),
                  "launching delay_kernel");
        send(positions, d.window->positions(k), 3 * m);
        if (d.blend_colors) {
            colors = take(d.free_colors, 4 * m, "keyframe colours");
            send(colors, d.window->colors(k), 4 * m);
        }
        check(cudaEventCreateWithFlags(&uploaded, cudaEventDisableTiming), "cudaEventCreate");
        check(cudaEventRecord(uploaded, d.copy_stream), "cudaEventRecord");
    } catch (...) {
        cudaStreamSynchronize(d.copy_stream);
        if (uploaded) cudaEventDestroy(uploaded);
        if (positions) d.free_positions.push_back(positions);
        if (colors) d.free_colors.push_back(colors);
        cudaGetLastError();  // thrown here: not for the next launch to report under its name
        throw;
    }
    d.positions[k] = positions;
    if (colors) d.colors[k] = colors;
    d.uploaded[k] = uploaded;
    d.transfers.ring_peak = std::max<uint64_t>(d.transfers.ring_peak, ++d.on_device);
}

void CudaBackend::key_left(size_t k) {
    Impl& d = *impl_;
    if (!d.streamed || k >= d.positions.size() || !d.positions[k]) return;
    // blend() returns once its frame is back on the host, so no kernel reads the buffer now;
    // its upload has long finished, but the host array is about to be reused.
    if (d.uploaded[k]) {
        check(cudaEventSynchronize(d.uploaded[k]), "uploading a keyframe");
        cudaEventDestroy(std::exchange(d.uploaded[k], nullptr));
    }
    --d.on_device;
    d.free_positions.push_back(std::exchange(d.positions[k], nullptr));
    if (d.blend_colors) d.free_colors.push_back(std::exchange(d.colors[k], nullptr));
}

void CudaBackend::set_triangles(const std::vector<uint32_t>& triangles) {
    Impl& d = *impl_;
    if (d.triangles || d.vertex_offsets)
        throw std::logic_error("CudaBackend::set_triangles: triangles are already set");
    const size_t t_count = triangles.size() / 3, m = d.vertices;
    if (triangles.size() % 3 != 0 || triangles.size() >= size_t(UINT32_MAX))
        throw std::invalid_argument(
            "CudaBackend::set_triangles: 3 indices per triangle, "
            "fewer than 2^32 in all");
    // vertex -> triangle lists (CSR), one entry per corner, in increasing triangle order:
    // the order in which core/normals.cpp adds a vertex's face normals.
    std::vector<uint32_t> offsets(m + 1, 0), list(triangles.size());
    for (uint32_t v : triangles) {
        if (v >= m)
            throw std::invalid_argument("CudaBackend::set_triangles: vertex " + std::to_string(v) +
                                        " of " + std::to_string(m));
        offsets[v + 1] += 1;
    }
    for (size_t v = 0; v < m; ++v) offsets[v + 1] += offsets[v];
    std::vector<uint32_t> next(offsets.begin(), offsets.end() - 1);
    for (size_t j = 0; j < triangles.size(); ++j) list[next[triangles[j]]++] = uint32_t(j / 3);

    size_t needed = (triangles.size() * 3 + m + 1) * sizeof(uint32_t) + m * 3 * sizeof(float);
    size_t available = d.available_bytes();
    if (needed > available)
        throw CudaMemoryError(std::to_string(t_count) + " triangles need " + mib(needed) +
                              " of device memory for normals and " + d.name + " has " +
                              mib(available) + " available");
    d.triangles = d.device_alloc<uint32_t>(triangles.size(), "triangles");
    d.vertex_offsets = d.device_alloc<uint32_t>(m + 1, "vertex -> triangle offsets");
    d.vertex_triangles = d.device_alloc<uint32_t>(list.size(), "vertex -> triangle lists");
    d.face_normals = d.device_alloc<float>(triangles.size(), "face normals");
    d.normals = d.device_alloc<float>(3 * m, "vertex normals");
    auto up = [&](void* dst, const void* src, size_t bytes) {
        if (bytes == 0) return;
        check(cudaMemcpy(dst, src, bytes, cudaMemcpyHostToDevice), "uploading triangles");
        d.transfers.topology_bytes += bytes;
    };
    up(d.triangles, triangles.data(), triangles.size() * sizeof(uint32_t));
    up(d.vertex_offsets, offsets.data(), offsets.size() * sizeof(uint32_t));
    up(d.vertex_triangles, list.data(), list.size() * sizeof(uint32_t));
    d.triangle_count = t_count;
    // As in the constructor: the normal kernels run on a non-blocking stream.
    check(cudaDeviceSynchronize(), "waiting for the triangle uploads (cudaDeviceSynchronize)");
}

void CudaBackend::use_frame_buffers(const std::vector<HostBuffer>& buffers) {
    Impl& d = *impl_;
    // Nothing in flight may use the buffers let go. Letting go never throws (the bake loop
    // does it while unwinding, after a kernel failed): the sticky error of a failed kernel
    // is the error of the call that saw it first.
    cudaError_t synced = cudaSuccess;
    for (cudaStream_t s : d.streams) {
        const cudaError_t e = cudaStreamSynchronize(s);
        if (synced == cudaSuccess) synced = e;
    }
    d.unregister_buffers();
    if (buffers.empty()) return;
    check(synced, "cudaStreamSynchronize");
    for (const HostBuffer& b : buffers) {
        if (!b.data || b.floats == 0) continue;
        if (cudaHostRegister(b.data, b.floats * sizeof(float), cudaHostRegisterDefault) ==
            cudaSuccess)
            d.registered.push_back(b);
        else
            cudaGetLastError();  // not pinnable here: that buffer goes through staging
    }
}

void CudaBackend::blend_with_normals(const std::vector<KeyWeight>& weights, float* positions,
                                     float* colors, float* normals) {
    Impl& d = *impl_;
    if (!d.vertex_offsets && d.vertices > 0)
        throw std::logic_error("CudaBackend::blend_with_normals: call set_triangles first");
    blend(weights, positions, colors);
    if (weights.empty() || d.vertices == 0) {
        // The frame is all zeros (or empty): every normal is the fallback (0, 0, 1).
        for (size_t v = 0; v < d.vertices; ++v)
            normals[3 * v] = 0, normals[3 * v + 1] = 0, normals[3 * v + 2] = 1;
        return;
    }
    int block = d.options.block;
    check(cuda::launch_face_normals(d.out_positions, d.triangles, d.triangle_count, d.face_normals,
                                    block, d.streams[0]),
          "launching face_normals_kernel");
    check(cuda::launch_vertex_normals(d.face_normals, d.vertex_offsets, d.vertex_triangles,
                                      d.vertices, d.normals, block, d.streams[0]),
          "launching vertex_normals_kernel");
    d.run_chunks(
        3, d.normals, normals, [](size_t, size_t, cudaStream_t) { return cudaSuccess; },
        "face_normals_kernel/vertex_normals_kernel");
}

CudaTransfers CudaBackend::transfers() const {
    return impl_->transfers;
}

}  // namespace kb

#include "cuda/blend_timing.h"

#include <cuda_runtime_api.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "cuda/kernels.h"

namespace kb {

namespace {

void check(cudaError_t e, const char* what) {
    if (e != cudaSuccess)
        throw std::runtime_error(std::string(what) + " failed (" + cudaGetErrorName(e) + ": " +
                                 cudaGetErrorString(e) + ")");
}

// Median milliseconds of `runs` timed calls of `work` on `stream`, after untimed ones for at
// least 200 ms (and 10 calls): a few µs of warm-up leave the clocks low.
template <class Work>
double median_ms(int runs, cudaStream_t stream, Work&& work) {
    cudaEvent_t start, stop;
    check(cudaEventCreate(&start), "cudaEventCreate");
    check(cudaEventCreate(&stop), "cudaEventCreate");
    auto warm_start = std::chrono::steady_clock::now();
    for (int i = 0;
         i < 10 || std::chrono::steady_clock::now() - warm_start < std::chrono::milliseconds(200);
         ++i) {
        check(work(), "warm-up");
        if (i % 8 == 7) check(cudaStreamSynchronize(stream), "cudaStreamSynchronize");
    }
    check(cudaStreamSynchronize(stream), "cudaStreamSynchronize");
    std::vector<float> ms(size_t(std::max(runs, 1)));
    for (float& t : ms) {
        check(cudaEventRecord(start, stream), "cudaEventRecord");
        check(work(), "timed run");
        check(cudaEventRecord(stop, stream), "cudaEventRecord");
        check(cudaEventSynchronize(stop), "cudaEventSynchronize");
        check(cudaEventElapsedTime(&t, start, stop), "cudaEventElapsedTime");
    }
    cudaEventDestroy(start);
    cudaEventDestroy(stop);
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    return ms[ms.size() / 2];
}

// Device buffers freed on every path out.
struct DeviceBuffers {
    std::vector<void*> pointers;
    ~DeviceBuffers() {
        for (void* p : pointers) cudaFree(p);
    }
    template <typename T>
    T* make(size_t bytes) {
        void* p = nullptr;
        check(cudaMalloc(&p, bytes), "cudaMalloc");
        pointers.push_back(p);
        check(cudaMemset(p, 0x3c, bytes), "cudaMemset");
        return static_cast<T*>(p);
    }
};

}  // namespace

CudaBlendTiming time_cuda_blend(size_t m, int runs, int block, size_t chunk) {
    const size_t bytes = m * 3 * sizeof(float);  // one #V by 3 array
    DeviceBuffers memory;
    float* arrays[4];
    for (float*& a : arrays) a = memory.make<float>(bytes);
    char* src = memory.make<char>(2 * bytes);
    char* dst = memory.make<char>(2 * bytes);
    void* host = nullptr;
    check(cudaMallocHost(&host, std::max<size_t>(bytes, 16)), "cudaMallocHost");
    cudaStream_t stream;
    check(cudaStreamCreate(&stream), "cudaStreamCreate");

    cuda::FixedKeys keys = {};
    keys.count = 3;
    for (int k = 0; k < 3; ++k) keys.keys[k] = arrays[k];
    keys.weights[0] = 0.25f, keys.weights[1] = 0.5f, keys.weights[2] = 0.25f;
    const size_t step = chunk == 0 ? std::max<size_t>(m, 1) : chunk;
    CudaBlendTiming t;
    try {
        // The chunks a bake launches (grid = ceil(n / block) each, the paper's rule), and one
        // launch over all m: the difference is what the chunks' launches and tails cost.
        auto chunks = [&](size_t each) {
            return median_ms(runs, stream, [&] {
                for (size_t first = 0; first < m; first += each) {
                    cudaError_t e = cuda::launch_blend_fixed(
                        keys, 3, first, std::min(each, m - first), arrays[3], block, stream);
                    if (e != cudaSuccess) return e;
                }
                return cudaSuccess;
            });
        };
        t.kernel_ms = chunks(step);
        t.kernel_one_ms = step >= m ? t.kernel_ms : chunks(std::max<size_t>(m, 1));
        // 2 x bytes copied = 2 x bytes read + 2 x bytes written: the kernel's 3 reads + 1 write.
        t.copy_ms = median_ms(runs, stream, [&] {
            return cudaMemcpyAsync(dst, src, 2 * bytes, cudaMemcpyDeviceToDevice, stream);
        });
        t.d2h_ms = median_ms(runs, stream, [&] {
            return cudaMemcpyAsync(host, arrays[3], bytes, cudaMemcpyDeviceToHost, stream);
        });
        t.h2d_ms = median_ms(runs, stream, [&] {
            return cudaMemcpyAsync(arrays[0], host, bytes, cudaMemcpyHostToDevice, stream);
        });
    } catch (...) {
        cudaStreamDestroy(stream);
        cudaFreeHost(host);
        throw;
    }
    cudaStreamDestroy(stream);
    cudaFreeHost(host);
    t.traffic_bytes = 4.0 * double(bytes);
    t.frame_bytes = double(bytes);
    return t;
}

}  // namespace kb

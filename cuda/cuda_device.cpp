// Finding a usable CUDA device without ever crashing or hanging a machine that has none.
#include <cuda_runtime_api.h>

#include <cstdlib>
#include <string>

#include "cuda/cuda_backend.h"
#include "cuda/kernels.h"

namespace kb {

namespace {

std::string error_text(cudaError_t e) {
    return std::string(cudaGetErrorName(e)) + ": " + cudaGetErrorString(e);
}

std::string cuda_version_text(int version) {  // 13000 -> "13.0"
    return std::to_string(version / 1000) + "." + std::to_string(version % 1000 / 10);
}

}  // namespace

int cuda_device_count(std::string* reason) {
    int count = 0;
    cudaError_t e = cudaGetDeviceCount(&count);
    if (e == cudaSuccess && count > 0) return count;
    std::string why;
    if (e == cudaSuccess || e == cudaErrorNoDevice) {
        why = "the NVIDIA driver reports no CUDA device";
        if (const char* visible = std::getenv("CUDA_VISIBLE_DEVICES"))
            why += std::string(" (CUDA_VISIBLE_DEVICES=\"") + visible + "\")";
    } else if (e == cudaErrorInsufficientDriver) {
        int driver = 0, runtime = 0;
        cudaDriverGetVersion(&driver);  // 0 when no driver is loaded at all
        cudaRuntimeGetVersion(&runtime);
        if (driver == 0)
            why = "no NVIDIA driver found: libcuda.so.1 is not installed or cannot be loaded";
        else
            why = "the NVIDIA driver supports CUDA " + cuda_version_text(driver) +
                  ", this keybake needs a driver for CUDA " + cuda_version_text(runtime) +
                  " or newer";
    } else {
        why = "cudaGetDeviceCount failed (" + error_text(e) + ")";
    }
    cudaGetLastError();  // clear it, so later calls do not see a stale error
    if (reason) *reason = why;
    return 0;
}

CudaDeviceStatus probe_cuda_device() {
    CudaDeviceStatus status;
    if (cuda_device_count(&status.reason) == 0) return status;
    cudaDeviceProp prop;
    cudaError_t e = cudaGetDeviceProperties(&prop, 0);
    if (e == cudaSuccess) e = cudaSetDevice(0);
    if (e == cudaSuccess) e = cudaFree(nullptr);  // creates the context
    if (e != cudaSuccess) {
        status.reason = "CUDA device 0 cannot be used (" + error_text(e) + ")";
        cudaGetLastError();
        return status;
    }
    std::string name = std::string("cuda:0 ") + prop.name;
    e = cuda::check_kernel_image();
    if (e != cudaSuccess) {
        status.reason = name + " (sm_" + std::to_string(prop.major) + std::to_string(prop.minor) +
                        ") cannot run this build's kernels, built for sm_75 and newer (" +
                        error_text(e) + ")";
        cudaGetLastError();
        return status;
    }
    status.usable = true;
    status.name = name;
    return status;
}

std::string cuda_block_problem(int block) {
    if (block < 32 || block > 1024 || block % 32 != 0)
        return std::to_string(block) + " threads per block: use a multiple of 32 from 32 to 1024";
    return "";
}

}  // namespace kb

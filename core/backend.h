#pragma once
// A backend blends one frame from the keyframes it holds: out = sum_k w_k K_k.
// The CPU backend is here; the CUDA one lives in cuda/.
#include <memory>
#include <string>
#include <vector>

#include "core/pose_set.h"
#include "core/schemes.h"

namespace kb {

class ThreadPool;

// A host array of `floats` floats.
struct HostBuffer {
    float* data = nullptr;
    size_t floats = 0;
};

class Backend {
public:
    virtual ~Backend() = default;
    // "cpu" or "cuda:0 <device name>".
    virtual std::string name() const = 0;
    // positions: #V by 3 floats. colors: #V by 4 floats, or null; written only when the
    // pose set blends colours.
    virtual void blend(const std::vector<KeyWeight>& weights, float* positions, float* colors) = 0;
    // The frame buffers the caller will blend into, for as long as it uses them (the bake
    // loop's two); an empty list releases them. A GPU backend pins them (cudaHostRegister)
    // and copies frames straight into them; the CPU backend has no use for it.
    virtual void use_frame_buffers(const std::vector<HostBuffer>& buffers) {}
};

// Blends on the pool's threads, reading the pose set in place (it must outlive the backend).
std::unique_ptr<Backend> make_cpu_backend(const PoseSet& poses, ThreadPool& pool);

// out[i] = sum_k w_k keys[k][i] for i in [begin, end): the CPU loop around blend.h's
// kernel body, unrolled for up to 4 keys so the compiler vectorises it.
void blend_range(const float* const* keys, const float* weights, int count, float* out,
                 size_t begin, size_t end);

}  // namespace kb

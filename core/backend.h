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

// The keyframes a blend reads, when they are not the pose set's own (a streamed set: the
// bake loop's window, core/key_window.h). Pointers stay valid while the key is in the window.
class KeyFrames {
public:
    virtual ~KeyFrames() = default;
    virtual const float* positions(size_t k) const = 0;  // #V by 3
    virtual const float* colors(size_t k) const = 0;     // #V by 4 when colours blend, else null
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
    // Where blend() finds the keyframes from now on: `keys` (a streamed set's window) or, for
    // null, the pose set's own arrays (a held set; the default).
    virtual void use_keys(const KeyFrames* keys) = 0;
    // Keyframe k has entered the window given to use_keys (its arrays are readable there
    // until key_left(k)): a GPU backend starts uploading it, overlapped with the blends of the
    // frames before it needs the key. After key_left(k) the backend no longer reads it.
    virtual void key_entered(size_t k) {}
    virtual void key_left(size_t k) {}
};

// Blends on the pool's threads, reading the pose set in place (it must outlive the backend).
std::unique_ptr<Backend> make_cpu_backend(const PoseSet& poses, ThreadPool& pool);

// out[i] = sum_k w_k keys[k][i] for i in [begin, end): the CPU loop around blend.h's
// kernel body, unrolled for up to 4 keys so the compiler vectorises it.
void blend_range(const float* const* keys, const float* weights, int count, float* out,
                 size_t begin, size_t end);

}  // namespace kb

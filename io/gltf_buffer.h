#pragma once
// Buffer stage of the glTF writer: the buffer views and accessors of a document, where each
// view's bytes sit (buffer 0: the .glb's BIN chunk or the .bin; buffer 1: the fallback that
// EXT_meshopt_compression decodes into, which has no data), and buffer 0 streamed to a file
// as the views are added, so that a morph target's bytes are on disk (not held) once its
// pose has been read. What goes in the views is io/gltf_layout's business.
#include <bit>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "io/gltf_compress.h"

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian");

namespace kb {

class AtomicFile;

namespace gltf {

constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

inline size_t align4(size_t n) {
    return (n + 3) & ~size_t(3);
}

// Bytes per component of an integer componentType (UNSIGNED_INT: 4).
inline size_t component_size(int type) {
    return type == kUnsignedByte ? 1 : type == kUnsignedShort ? 2 : 4;
}

// Counts what a view writes, so a wrong planned length is caught before the file is final.
struct ViewOut {
    AtomicFile& file;
    size_t written = 0;
    void write(const void* data, size_t size);
};

struct View {
    size_t offset = 0, length = 0;  // in its buffer
    int buffer = 0;                 // 1: the meshopt fallback buffer, which has no data
    int target = 0, stride = 0;
    // Set: the view's data is this encoding (mode, filter, count, stride; its bytes already
    // written, so `data` is empty), meshopt_length bytes at meshopt_offset in buffer 0.
    std::shared_ptr<const MeshoptView> meshopt;
    size_t meshopt_offset = 0, meshopt_length = 0;
    size_t stored_offset() const { return meshopt ? meshopt_offset : offset; }
    size_t stored_length() const { return meshopt ? meshopt_length : length; }
};

struct SparsePart {
    size_t count = 0;
    int index_type = kUnsignedInt;
    int indices_view = -1, values_view = -1;
};

struct Accessor {
    int view = -1;  // -1: all zeros (or sparse)
    int component = kFloat;
    bool normalized = false;
    size_t count = 0;
    const char* type = "SCALAR";
    std::vector<double> min, max;
    std::optional<SparsePart> sparse;
};

// The views in the order they are added, each placed after the previous one of its buffer
// (4-byte aligned), and buffer 0's bytes written to the file given to stream_to() as each
// view is added: zeros up to its offset, then the view. Only the plan is kept.
class Buffers {
public:
    // Where buffer 0 goes; set before the first view is added.
    // What is written is made durable every 4 MiB while the rest is computed
    // (AtomicFile::sync_every), so the fsync at the end has little left to wait for.
    void stream_to(AtomicFile& file);
    // A view of buffer 0 of `length` bytes, which `write` produces now. Throws
    // std::logic_error when it writes other than `length` bytes, or without stream_to().
    int add_view(size_t length, int target, int stride, const std::function<void(ViewOut&)>& write);
    // A view of the fallback buffer whose data is `encoded`, stored (now) in buffer 0.
    int add_meshopt_view(MeshoptView encoded, int target, int stride);
    int add_accessor(Accessor a);

    const std::vector<View>& views() const { return views_; }
    const std::vector<Accessor>& accessors() const { return accessors_; }
    size_t length() const { return length_; }                    // buffer 0
    size_t fallback_length() const { return fallback_length_; }  // buffer 1, --compress only

    // Buffer 0's last view is added: writes the zeros that pad it to length().
    void finish();

private:
    // Zeros up to `offset`, then `write`'s `length` bytes.
    void put(size_t offset, size_t length, const std::function<void(ViewOut&)>& write);

    AtomicFile* file_ = nullptr;
    size_t written_ = 0;  // bytes of buffer 0 in file_
    std::vector<View> views_;
    std::vector<Accessor> accessors_;
    size_t length_ = 0;
    size_t fallback_length_ = 0;
};

}  // namespace gltf
}  // namespace kb

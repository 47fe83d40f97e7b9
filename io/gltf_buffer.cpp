#include "io/gltf_buffer.h"

#include <stdexcept>
#include <string>

#include "io/atomic_file.h"

namespace kb::gltf {

void ViewOut::write(const void* data, size_t size) {
    file.write(data, size);
    written += size;
}

int Buffers::add_view(size_t length, int target, int stride, std::function<void(ViewOut&)> write) {
    View v;
    v.offset = length_;
    v.length = length;
    v.target = target;
    v.stride = stride;
    v.write = std::move(write);
    length_ = align4(length_ + length);
    views_.push_back(std::move(v));
    return int(views_.size() - 1);
}

int Buffers::add_meshopt_view(MeshoptView encoded, int target, int stride) {
    View v;
    v.buffer = 1;
    v.offset = fallback_length_;
    v.length = encoded.count * encoded.stride;
    v.target = target;
    v.stride = stride;
    fallback_length_ = align4(fallback_length_ + v.length);
    auto shared = std::make_shared<const MeshoptView>(std::move(encoded));
    v.meshopt_offset = length_;
    length_ = align4(length_ + shared->data.size());
    v.write = [shared](ViewOut& out) { out.write(shared->data.data(), shared->data.size()); };
    v.meshopt = std::move(shared);
    views_.push_back(std::move(v));
    return int(views_.size() - 1);
}

int Buffers::add_accessor(Accessor a) {
    accessors_.push_back(std::move(a));
    return int(accessors_.size() - 1);
}

void Buffers::write(AtomicFile& file) const {
    static const char zeros[4] = {0, 0, 0, 0};
    size_t at = 0;
    for (const View& v : views_) {
        file.write(zeros, v.stored_offset() - at);
        ViewOut out{file};
        v.write(out);
        if (out.written != v.stored_length())
            throw std::logic_error("glTF writer: view planned as " +
                                   std::to_string(v.stored_length()) + " bytes wrote " +
                                   std::to_string(out.written));
        at = v.stored_offset() + v.stored_length();
    }
    file.write(zeros, length_ - at);
}

}  // namespace kb::gltf

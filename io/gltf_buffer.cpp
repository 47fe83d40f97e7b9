#include "io/gltf_buffer.h"

#include <stdexcept>
#include <string>

#include "io/atomic_file.h"

namespace kb::gltf {

void ViewOut::write(const void* data, size_t size) {
    file.write(data, size);
    written += size;
}

int Buffers::add_view(size_t length, int target, int stride,
                      const std::function<void(ViewOut&)>& write) {
    View v;
    v.offset = length_;
    v.length = length;
    v.target = target;
    v.stride = stride;
    put(v.offset, length, write);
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
    v.meshopt_offset = length_;
    v.meshopt_length = encoded.data.size();
    put(v.meshopt_offset, v.meshopt_length,
        [&encoded](ViewOut& out) { out.write(encoded.data.data(), encoded.data.size()); });
    length_ = align4(length_ + v.meshopt_length);
    encoded.data = {};  // on disk now; the document needs only the rest
    v.meshopt = std::make_shared<const MeshoptView>(std::move(encoded));
    views_.push_back(std::move(v));
    return int(views_.size() - 1);
}

int Buffers::add_accessor(Accessor a) {
    accessors_.push_back(std::move(a));
    return int(accessors_.size() - 1);
}

namespace {
const char kZeros[4] = {0, 0, 0, 0};
}  // namespace

void Buffers::stream_to(AtomicFile& file) {
    file_ = &file;
    file.sync_every(size_t(4) << 20);
}

void Buffers::put(size_t offset, size_t length, const std::function<void(ViewOut&)>& write) {
    if (!file_) throw std::logic_error("glTF writer: a buffer view added before stream_to()");
    file_->write(kZeros, offset - written_);
    ViewOut out{*file_};
    write(out);
    if (out.written != length)
        throw std::logic_error("glTF writer: view planned as " + std::to_string(length) +
                               " bytes wrote " + std::to_string(out.written));
    written_ = offset + length;
}

void Buffers::finish() {
    if (file_) file_->write(kZeros, length_ - written_);
    written_ = length_;
}

}  // namespace kb::gltf

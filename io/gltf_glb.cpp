#include "io/gltf_glb.h"

#include <cstdint>
#include <string>

#include "core/error.h"
#include "io/atomic_file.h"

namespace kb::gltf {

namespace {

constexpr size_t kMaxGlb = 0xFFFFFFFFu;  // GLB lengths are uint32
constexpr uint32_t kMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kVersion = 2;
constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;   // "BIN\0"
constexpr size_t kHeaderSize = 12, kChunkHeaderSize = 8;
// Binary chunks from this size on are written in place (see write_glb); below it, the copy
// costs little and the file has no block of padding.
constexpr size_t kInPlaceAtLeast = size_t(8) << 20;
constexpr size_t kBlock = 4096;

}  // namespace

void write_glb(const std::string& path, std::string json, const Buffers& buffers, AtomicFile& bin) {
    // A large binary chunk stays where it was streamed: `bin` is then the .glb's own
    // temporary, and the header, JSON and chunk header go in front of it as whole blocks
    // (AtomicFile::insert_front), the JSON padded with spaces to the block (under 4 KiB in
    // files of kInPlaceAtLeast or more). The padding depends on the document alone, so the
    // bytes are the same where the filesystem cannot insert and the chunk is copied.
    const bool in_place = buffers.length() >= kInPlaceAtLeast;
    size_t prefix = kHeaderSize + kChunkHeaderSize + json.size() + kChunkHeaderSize;
    const size_t align = in_place ? kBlock : 4;
    json.append((align - prefix % align) % align, ' ');
    prefix = kHeaderSize + kChunkHeaderSize + json.size() + kChunkHeaderSize;
    const size_t total = prefix + buffers.length();
    if (total > kMaxGlb)
        throw OutputError(path + ": " + std::to_string(total) +
                          " bytes is over the 4 GiB limit of .glb; write .gltf");
    std::string head;
    head.reserve(prefix);
    const uint32_t header[5] = {kMagic, kVersion, uint32_t(total), uint32_t(json.size()),
                                kJsonChunk};
    head.append(reinterpret_cast<const char*>(header), sizeof header);
    head += json;
    const uint32_t chunk[2] = {uint32_t(buffers.length()), kBinChunk};
    head.append(reinterpret_cast<const char*>(chunk), sizeof chunk);
    if (in_place && bin.path() == path && bin.insert_front(head)) {
        bin.commit();
        return;
    }
    AtomicFile file(path);
    file.write(head);
    file.append(bin, buffers.length());
    file.commit();
}

}  // namespace kb::gltf

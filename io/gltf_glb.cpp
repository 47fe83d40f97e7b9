#include "io/gltf_glb.h"

#include <cstdint>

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

}  // namespace

void write_glb(const std::string& path, std::string json, const Buffers& buffers, AtomicFile& bin) {
    while (json.size() % 4) json += ' ';
    const size_t total =
        kHeaderSize + kChunkHeaderSize + json.size() + kChunkHeaderSize + buffers.length();
    if (total > kMaxGlb)
        throw OutputError(path + ": " + std::to_string(total) +
                          " bytes is over the 4 GiB limit of .glb; write .gltf");
    AtomicFile file(path);
    const uint32_t header[5] = {kMagic, kVersion, uint32_t(total), uint32_t(json.size()),
                                kJsonChunk};
    file.write(header, sizeof header);
    file.write(json);
    const uint32_t chunk[2] = {uint32_t(buffers.length()), kBinChunk};
    file.write(chunk, sizeof chunk);
    file.append(bin, buffers.length());
    file.commit();
}

}  // namespace kb::gltf

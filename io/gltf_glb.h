#pragma once
// GLB stage of the glTF writer: the binary container (glTF 2.0 §4.4) of one document: the
// 12-byte header, the JSON chunk padded with spaces to 4 bytes, the BIN chunk holding
// buffer 0 (copied from the scratch file it was streamed to), written through AtomicFile.
#include <string>

#include "io/gltf_buffer.h"

namespace kb::gltf {

// Writes and commits `path`, its BIN chunk the first buffers.length() bytes of `bin`.
// Throws OutputError, before creating the file, when the whole is over the 4 GiB that GLB's
// uint32 lengths can say.
void write_glb(const std::string& path, std::string json, const Buffers& buffers, AtomicFile& bin);

}  // namespace kb::gltf

#pragma once
// GLB stage of the glTF writer: the binary container (glTF 2.0 §4.4) of one document: the
// 12-byte header, the JSON chunk padded with spaces, the BIN chunk holding buffer 0 (written
// where it was streamed, or copied from the scratch file it was streamed to), written through
// AtomicFile.
#include <string>

#include "io/gltf_buffer.h"

namespace kb::gltf {

// Writes and commits `path`, its BIN chunk the first buffers.length() bytes of `bin`: a
// large chunk (8 MiB or more) in place when `bin` is an AtomicFile for `path` itself and
// its filesystem can insert blocks in front (then `bin` is committed), else copied into a
// new AtomicFile. The JSON is padded with spaces to 4 bytes, and a large chunk's to the next
// 4096-byte boundary of the chunk header's end, wherever the file is written.
// Throws OutputError, before creating the file, when the whole is over the 4 GiB that GLB's
// uint32 lengths can say.
void write_glb(const std::string& path, std::string json, const Buffers& buffers, AtomicFile& bin);

}  // namespace kb::gltf

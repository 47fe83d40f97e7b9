#pragma once
// Strict readers for pose meshes. PLY and OFF are parsed by keybake's own readers
// (io/ply_reader.cpp, io/off_reader.cpp); OBJ/STL/OM go through OpenMesh with the same
// post-checks. Every problem throws kb::InputError whose message starts with the file
// name and says where (line or byte offset, element) and what.
#include <cstddef>
#include <string>

#include "core/mesh.h"

namespace kb {

// Parses a PLY file held in memory. `name` is used in error messages only.
Mesh parse_ply(const char* data, size_t size, const std::string& name);

// Parses an OFF file (OFF, COFF, NOFF, CNOFF, 4OFF where meaningful, OFF BINARY).
Mesh parse_off(const char* data, size_t size, const std::string& name);

// Reads a pose file, choosing the reader from the extension (case-insensitive):
// .ply, .off -> our parsers; .obj, .stl, .om -> OpenMesh. Unknown extension: InputError.
Mesh read_mesh(const std::string& path);

}  // namespace kb

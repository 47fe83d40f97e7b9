#pragma once
// File-name helpers every reader, writer and command shares.
#include <string>

namespace kb {

// ".PLY" -> ".ply": the extension of `path` (with its dot), ASCII letters lowered; "" when
// there is none.
std::string lower_extension(const std::string& path);

}  // namespace kb

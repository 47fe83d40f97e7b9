#pragma once
// The two error types every layer throws. cli/ maps them to exit codes:
// InputError -> 2 (bad usage or bad input), UnavailableError -> 3 (device or feature
// missing); anything else -> 1.
#include <stdexcept>
#include <string>

namespace kb {

// Bad input or bad usage. The message already names the file (when there is one),
// the place (line, byte offset, element) and the problem: "poses/a.ply: line 12: ...".
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A requested device or feature is not available in this build or on this machine.
struct UnavailableError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Output could not be written (disk full, permission, missing directory...).
struct OutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace kb

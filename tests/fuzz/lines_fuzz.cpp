// libFuzzer target: the vertex-line walks of the topology check (io/vertex_lines.h), the
// blockwise ones against the token walk. A finding is a crash, a sanitizer report, an
// exception, or a result that breaks tests/fuzz/fuzz_checks.h's check_lines.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string problem = kb::fuzz::check_lines(reinterpret_cast<const char*>(data), size);
    if (!problem.empty()) {
        std::fprintf(stderr, "check_lines: %s\n", problem.c_str());
        std::abort();
    }
    return 0;
}

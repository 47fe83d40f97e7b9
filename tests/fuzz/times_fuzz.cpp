// libFuzzer target: the --times / --times-file parser (parse_times) and the timeline built from it.
// A finding is a crash, a sanitizer report, an exception other than kb::InputError, or a result
// that breaks tests/fuzz/fuzz_checks.h.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string problem = kb::fuzz::check_times(reinterpret_cast<const char*>(data), size);
    if (!problem.empty()) {
        std::fprintf(stderr, "check_times: %s\n", problem.c_str());
        std::abort();
    }
    return 0;
}

// The entry points of keybake-render.so, the plugin keybake loads for `keybake render` and
// the render rows of `keybake bench`.
#include "core/error.h"
#include "render/render_bench.h"
#include "render/render_job.h"

namespace {

[[noreturn]] void other_build() {
    throw kb::UnavailableError(
        "the renderer plugin keybake-render.so is from another keybake build; reinstall "
        "keybake (or rebuild both)");
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void keybake_render_run(
    unsigned abi, const kb::RenderJob& job, kb::RenderReport& report) {
    if (abi != kb::render_abi()) other_build();
    report = kb::run_render_job(job);
}

extern "C" __attribute__((visibility("default"))) void keybake_render_bench(
    unsigned abi, const kb::RenderBenchJob& job, kb::RenderBenchResult& result) {
    if (abi != kb::render_bench_abi()) other_build();
    result = kb::run_render_bench(job);
}

// The entry points of keybake-render.so, the plugin keybake loads for `keybake render` and
// the render rows of `keybake bench`.
#include "core/error.h"
#include "render/render_bench.h"
#include "render/render_job.h"
#include "render/texture_convert.h"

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

// A texture glTF cannot carry, as PNG (render/texture_convert.h). Never throws.
extern "C" __attribute__((visibility("default"))) bool keybake_texture_to_png(
    unsigned abi, const std::string& path, std::string& png, std::string& problem) {
    if (abi != kb::texture_convert_abi()) {
        problem = path +
                  ": not a PNG or JPEG file, and the renderer plugin keybake-render.so that "
                  "converts it is from another keybake build";
        return false;
    }
    return kb::convert_texture_to_png(path, png, problem);
}

// The entry point of keybake-render.so, the plugin keybake loads for `keybake render`.
#include "core/error.h"
#include "render/render_job.h"

extern "C" __attribute__((visibility("default"))) void keybake_render_run(
    unsigned abi, const kb::RenderJob& job, kb::RenderReport& report) {
    if (abi != kb::render_abi())
        throw kb::UnavailableError(
            "the renderer plugin keybake-render.so is from another keybake build; reinstall "
            "keybake (or rebuild both)");
    report = kb::run_render_job(job);
}

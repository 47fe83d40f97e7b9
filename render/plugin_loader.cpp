#include "render/plugin_loader.h"

#include <dlfcn.h>
#include <malloc.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "core/error.h"

namespace kb {

namespace {

void* load_plugin() {
    // llvmpipe allocates and frees big blocks every frame: trimming the heap each time makes
    // it several times slower (measured: 34 against 7.4 ms a frame), so keep freed memory
    // and skip mmap for its buffers.
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
    mallopt(M_MMAP_THRESHOLD, 256 << 20);

    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    std::vector<std::filesystem::path> places;
    if (!ec) {
        places.push_back(exe.parent_path() / "keybake-render.so");
        places.push_back(exe.parent_path().parent_path() / "lib" / "keybake" / "keybake-render.so");
    }
    std::string tried;
    for (const auto& path : places) {
        if (!std::filesystem::exists(path)) {
            tried += (tried.empty() ? "" : ", ") + path.string();
            continue;
        }
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle)
            throw UnavailableError("keybake render: cannot load the renderer " + path.string() +
                                   ": " + dlerror() +
                                   " (it needs OSMesa and OpenImageIO: libosmesa6, "
                                   "libopenimageio2.4)");
        return handle;
    }
    throw UnavailableError(
        "keybake render: the renderer plugin keybake-render.so is not installed (looked for " +
        tried + ")");
}

}  // namespace

void* render_plugin_symbol(const char* name) {
    static std::mutex mutex;
    static void* handle = nullptr;
    std::lock_guard<std::mutex> lock(mutex);
    if (!handle) handle = load_plugin();
    void* symbol = dlsym(handle, name);
    if (!symbol)
        throw UnavailableError(std::string("keybake render: the renderer plugin has no ") + name +
                               ": it is not keybake's plugin, or from another version");
    return symbol;
}

}  // namespace kb

#include "render/plugin_loader.h"

#include <dlfcn.h>
#include <malloc.h>

#include <cstdlib>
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
    // Loaded by Python (import keybake): beside the build's binary (build/python/keybake/ ->
    // build/), or the install's lib/keybake/ (P/lib/python3.X/site-packages/keybake/ ->
    // P/lib/keybake/). KEYBAKE_RENDER_PLUGIN names the file for any other layout.
    Dl_info self = {};
    if (dladdr(reinterpret_cast<void*>(&load_plugin), &self) && self.dli_fname) {
        std::error_code same_ec;
        std::filesystem::path lib = std::filesystem::absolute(self.dli_fname, ec);
        if (!ec && !std::filesystem::equivalent(lib, exe, same_ec)) {
            std::filesystem::path dir = lib.parent_path();
            places.push_back(dir.parent_path().parent_path() / "keybake-render.so");
            places.push_back(dir.parent_path().parent_path().parent_path().parent_path() /
                             "keybake" / "keybake-render.so");
        }
    }
    if (const char* given = std::getenv("KEYBAKE_RENDER_PLUGIN"); given && *given)
        places.insert(places.begin(), given);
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

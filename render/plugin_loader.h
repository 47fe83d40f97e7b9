#pragma once
// The renderer plugin, keybake-render.so (OSMesa + OpenImageIO: hundreds of shared
// libraries that bake and info never load), found beside the binary (a build tree) or in
// ../lib/keybake/ (an install), loaded on first use and never unloaded.

namespace kb {

// The plugin's entry point `name`. Loading also tunes malloc for llvmpipe (see the .cpp).
// Throws UnavailableError (exit 3) when the plugin is missing, cannot load or lacks `name`.
void* render_plugin_symbol(const char* name);

}  // namespace kb

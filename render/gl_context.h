#pragma once
// An offscreen OpenGL context through OSMesa (Mesa's llvmpipe): no display, no GPU.
// Rendering goes to framebuffer objects, so the context's own buffer is tiny. A context is
// current on the thread that created it and must be used and destroyed there.
#include <memory>
#include <string>

namespace kb {

class GlContext {
public:
    // Asks for a 3.3 core profile and falls back to what OSMesa offers (a compatibility
    // context), which must still be OpenGL 3.3 or newer. Throws UnavailableError saying
    // what was offered when no usable context can be made.
    GlContext();
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    const std::string& version() const { return version_; }    // GL_VERSION
    const std::string& renderer() const { return renderer_; }  // GL_RENDERER
    bool core_profile() const { return core_; }
    int max_samples() const { return max_samples_; }
    int max_size() const { return max_size_; }  // largest renderbuffer side

private:
    struct State;
    std::unique_ptr<State> state_;
    std::string version_, renderer_;
    bool core_ = false;
    int max_samples_ = 1, max_size_ = 0;
};

}  // namespace kb

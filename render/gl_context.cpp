#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <cstdio>
#include <vector>

#include "core/error.h"
#include "render/gl.h"

namespace kb {

struct GlContext::State {
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer;  // the default framebuffer: unused, but must exist
};

namespace {

std::string gl_string(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

GlContext::GlContext() : state_(std::make_unique<State>()) {
    const int core[] = {OSMESA_FORMAT,
                        OSMESA_RGBA,
                        OSMESA_DEPTH_BITS,
                        24,
                        OSMESA_STENCIL_BITS,
                        0,
                        OSMESA_PROFILE,
                        OSMESA_CORE_PROFILE,
                        OSMESA_CONTEXT_MAJOR_VERSION,
                        3,
                        OSMESA_CONTEXT_MINOR_VERSION,
                        3,
                        0};
    state_->context = OSMesaCreateContextAttribs(core, nullptr);
    core_ = state_->context != nullptr;
    if (!state_->context) state_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!state_->context)
        throw UnavailableError(
            "OSMesa could not create an OpenGL context (neither a 3.3 core profile nor a "
            "compatibility one): keybake render needs Mesa's OSMesa with llvmpipe or softpipe");
    const int side = 16;
    state_->buffer.resize(side * side * 4);
    if (!OSMesaMakeCurrent(state_->context, state_->buffer.data(), GL_UNSIGNED_BYTE, side, side)) {
        OSMesaDestroyContext(state_->context);
        throw UnavailableError("OSMesa created a context but could not make it current");
    }
    version_ = gl_string(GL_VERSION);
    renderer_ = gl_string(GL_RENDERER);
    int major = 0, minor = 0;
    std::sscanf(version_.c_str(), "%d.%d", &major, &minor);
    if (major * 10 + minor < 33) {
        std::string offered = version_ + " (" + renderer_ + ")";
        OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
        OSMesaDestroyContext(state_->context);
        throw UnavailableError("OSMesa offers OpenGL " + offered +
                               " but no 3.3 context: keybake render needs OpenGL 3.3 (is "
                               "MESA_GL_VERSION_OVERRIDE set?)");
    }
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples_);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size_);
    if (max_samples_ < 1) max_samples_ = 1;
}

GlContext::~GlContext() {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(state_->context);
}

}  // namespace kb

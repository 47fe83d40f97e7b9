#pragma once
// OpenGL declarations for render/: libOSMesa exports every GL entry point itself, so the
// prototypes are used directly (no loader).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>

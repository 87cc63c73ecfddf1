#pragma once
// The OpenGL API as used inside render/: Mesa's headers with prototypes for
// GL 3.3 core entry points (libOSMesa exports them all, so no loader).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>

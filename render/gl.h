// The one place render/ and app/gui/ get OpenGL from: core 3.3 entry points straight from
// Mesa's libGL (GL_GLEXT_PROTOTYPES is defined by render/CMakeLists.txt, so no loader).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>

// OpenGL 3.3 core declarations for egonav's own GL calls (textures, FBOs).
// GLVND's libOpenGL exports every core entry point, so prototypes link
// directly and no loader is needed; ImGui's OpenGL3 backend keeps its own.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

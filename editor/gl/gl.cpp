#include "gl/gl.h"

#include <cstdio>

namespace mofa::gl {

#define MOFA_GL_DEFINE(type, name) type name = nullptr;
MOFA_GL_FUNCTIONS(MOFA_GL_DEFINE)
#undef MOFA_GL_DEFINE

bool load(GetProc get_proc, std::string* error) {
#define MOFA_GL_LOAD(type, name)                                   \
  name = reinterpret_cast<type>(get_proc(#name));                  \
  if (!name) {                                                     \
    *error = "OpenGL function " #name " is not available";         \
    return false;                                                  \
  }
  MOFA_GL_FUNCTIONS(MOFA_GL_LOAD)
#undef MOFA_GL_LOAD
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    *error = std::string("OpenGL 3.3 core is needed; the context is ") + (v ? v : "unknown");
    return false;
  }
  return true;
}

}  // namespace mofa::gl

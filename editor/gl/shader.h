// GLSL programs from the files in shaders/. Errors name the file and carry
// the driver's log, so a broken or missing shader says what to fix.
#pragma once

#include <string>

#include "gl/gl.h"

namespace mofa::gl {

// Compiles resource_path("shaders/" + vertex + ".vert") and ("shaders/" +
// fragment + ".frag") and links them. False with *error
// ("shaders/mesh.frag: 0:12(3): error: ...").
bool load_program(const std::string& vertex, const std::string& fragment, GLuint* program, std::string* error);

}  // namespace mofa::gl

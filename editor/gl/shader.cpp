#include "gl/shader.h"

#include <vector>

#include "io/file_io.h"
#include "io/resources.h"

namespace mofa::gl {
namespace {

bool compile(GLenum type, const std::string& path, GLuint* shader, std::string* error) {
  std::string source;
  if (!read_file(path, &source, error)) return false;
  *shader = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(*shader, 1, &src, nullptr);
  glCompileShader(*shader);
  GLint ok = 0;
  glGetShaderiv(*shader, GL_COMPILE_STATUS, &ok);
  if (ok) return true;
  GLint len = 0;
  glGetShaderiv(*shader, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(static_cast<size_t>(len > 1 ? len : 1), '\0');
  glGetShaderInfoLog(*shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
  glDeleteShader(*shader);
  *error = path + ": " + log.data();
  return false;
}

}  // namespace

bool load_program(const std::string& vertex, const std::string& fragment, GLuint* program, std::string* error) {
  const std::string vs_path = resource_path("shaders/" + vertex + ".vert");
  const std::string fs_path = resource_path("shaders/" + fragment + ".frag");
  GLuint vs = 0, fs = 0;
  if (!compile(GL_VERTEX_SHADER, vs_path, &vs, error)) return false;
  if (!compile(GL_FRAGMENT_SHADER, fs_path, &fs, error)) {
    glDeleteShader(vs);
    return false;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    *error = vs_path + " + " + fs_path + ": link failed: " + log;
    return false;
  }
  *program = p;
  return true;
}

}  // namespace mofa::gl

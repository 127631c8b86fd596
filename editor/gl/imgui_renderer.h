// Draws Dear ImGui's ImDrawData with our GL 3.3 loader (gl/gl.h): the
// same code in the window and under OSMesa. Debian's prebuilt OpenGL3
// backend loads GL through libGL/GLX and fails under OSMesa.
#pragma once

#include <string>

#include "gl/gl.h"

struct ImDrawData;

namespace mofa::gl {

class ImGuiRenderer {
 public:
  ImGuiRenderer() = default;
  ImGuiRenderer(const ImGuiRenderer&) = delete;
  ImGuiRenderer& operator=(const ImGuiRenderer&) = delete;
  ~ImGuiRenderer();

  // Needs a current context and an ImGui context; uploads the font atlas.
  bool init(std::string* error);
  // Into the bound framebuffer, whose size is the display size times the
  // framebuffer scale. Leaves blending and scissor as it found them off.
  void render(const ImDrawData* data);

 private:
  GLuint program_ = 0, vao_ = 0, vbo_ = 0, ebo_ = 0, font_ = 0;
  GLint u_projection_ = -1, u_texture_ = -1;
};

}  // namespace mofa::gl

// Draws a Scene into an offscreen multisampled target, then resolves it
// straight into the default framebuffer under the (transparent) viewport
// panel: one blit, no extra textured pass, which llvmpipe pays for per pixel.
// The window and the headless renderer draw the 3D view the same way.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gl/gl.h"
#include "render/scene.h"

namespace mofa {

class SceneRenderer {
 public:
  SceneRenderer() = default;
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;
  ~SceneRenderer();

  bool init(int msaa_samples, std::string* error);
  void set_samples(int msaa_samples);  // reallocates the target at the next render
  // Renders at width x height pixels (the target is resized as needed).
  void render(const Scene& scene, int width, int height);
  // Resolves the last render into framebuffer 0 with its lower-left corner
  // at (x, y) pixels.
  void present(int x, int y);

 private:
  struct Mesh {
    GLuint vao = 0, vbo = 0, instances = 0;
    GLsizei vertex_count = 0;
  };
  void resize(int width, int height);
  void draw_instances(Mesh& mesh, const std::vector<MeshInstance>& list);
  void draw_lines(const std::vector<LineVertex>& lines);
  // A body's mesh on the GPU, made the first time its Character is drawn
  // and dropped after a frame that does not draw it.
  struct SkinnedMeshGL {
    std::shared_ptr<const Character> character;
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei index_count = 0;
    bool used = false;
  };
  SkinnedMeshGL& skinned_mesh(const std::shared_ptr<const Character>& c);
  void draw_bodies(const std::vector<Body>& bodies);

  int samples_ = 4, width_ = 0, height_ = 0;
  GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;
  GLuint mesh_program_ = 0, line_program_ = 0;
  GLint mesh_vp_ = -1, mesh_light_ = -1, mesh_camera_ = -1, line_vp_ = -1;
  GLuint skin_program_ = 0, joints_ubo_ = 0;
  GLint skin_vp_ = -1, skin_light_ = -1, skin_camera_ = -1, skin_color_ = -1;
  std::vector<SkinnedMeshGL> skinned_;
  Mesh bone_, sphere_;
  GLuint line_vao_ = 0, line_vbo_ = 0;
};

}  // namespace mofa

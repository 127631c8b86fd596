#include "render/scene_renderer.h"

#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <vector>

#include "gl/shader.h"

namespace mofa {
namespace {

struct Vertex {
  glm::vec3 position, normal;
};

// Blender-style octahedral bone, base at the origin, tip at (0,1,0), the
// widest ring (radius 1) a fifth of the way up; flat normals.
std::vector<Vertex> bone_mesh() {
  const glm::vec3 base(0, 0, 0), tip(0, 1, 0);
  const glm::vec3 ring[4] = {{1, 0.2f, 0}, {0, 0.2f, 1}, {-1, 0.2f, 0}, {0, 0.2f, -1}};
  std::vector<Vertex> v;
  auto tri = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    v.push_back({a, n});
    v.push_back({b, n});
    v.push_back({c, n});
  };
  for (int i = 0; i < 4; ++i) {
    const glm::vec3 a = ring[i], b = ring[(i + 1) % 4];
    tri(base, b, a);
    tri(tip, a, b);
  }
  return v;
}

// UV sphere of radius 1, smooth normals.
std::vector<Vertex> sphere_mesh(int slices, int stacks) {
  auto at = [&](int i, int j) {
    const float theta = static_cast<float>(M_PI) * j / stacks, phi = 2.0f * static_cast<float>(M_PI) * i / slices;
    const glm::vec3 p(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    return Vertex{p, p};
  };
  std::vector<Vertex> v;
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const Vertex a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      v.insert(v.end(), {a, b, c, a, c, d});
    }
  }
  return v;
}

void make_mesh(const std::vector<Vertex>& vertices, GLuint* vao, GLuint* vbo, GLuint* instances) {
  glGenVertexArrays(1, vao);
  glGenBuffers(1, vbo);
  glGenBuffers(1, instances);
  glBindVertexArray(*vao);
  glBindBuffer(GL_ARRAY_BUFFER, *vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(sizeof(glm::vec3)));
  glBindBuffer(GL_ARRAY_BUFFER, *instances);
  for (int k = 0; k < 5; ++k) {  // 4 model columns + colour
    glEnableVertexAttribArray(2 + k);
    glVertexAttribPointer(2 + k, 4, GL_FLOAT, GL_FALSE, sizeof(MeshInstance),
                          reinterpret_cast<void*>(sizeof(glm::vec4) * k));
    glVertexAttribDivisor(2 + k, 1);
  }
  glBindVertexArray(0);
}

}  // namespace

SceneRenderer::~SceneRenderer() {
  if (!mesh_program_) return;
  glDeleteProgram(mesh_program_);
  glDeleteProgram(line_program_);
  for (Mesh* m : {&bone_, &sphere_}) {
    glDeleteVertexArrays(1, &m->vao);
    glDeleteBuffers(1, &m->vbo);
    glDeleteBuffers(1, &m->instances);
  }
  glDeleteVertexArrays(1, &line_vao_);
  glDeleteBuffers(1, &line_vbo_);
  glDeleteFramebuffers(1, &msaa_fbo_);
  glDeleteRenderbuffers(1, &msaa_color_);
  glDeleteRenderbuffers(1, &msaa_depth_);
}

bool SceneRenderer::init(int msaa_samples, std::string* error) {
  samples_ = msaa_samples;
  if (!gl::load_program("mesh", &mesh_program_, error) || !gl::load_program("line", &line_program_, error))
    return false;
  mesh_vp_ = glGetUniformLocation(mesh_program_, "u_view_projection");
  mesh_light_ = glGetUniformLocation(mesh_program_, "u_light_dir");
  mesh_camera_ = glGetUniformLocation(mesh_program_, "u_camera_dir");
  line_vp_ = glGetUniformLocation(line_program_, "u_view_projection");

  const std::vector<Vertex> bone = bone_mesh(), sphere = sphere_mesh(16, 10);
  make_mesh(bone, &bone_.vao, &bone_.vbo, &bone_.instances);
  bone_.vertex_count = static_cast<GLsizei>(bone.size());
  make_mesh(sphere, &sphere_.vao, &sphere_.vbo, &sphere_.instances);
  sphere_.vertex_count = static_cast<GLsizei>(sphere.size());

  glGenVertexArrays(1, &line_vao_);
  glGenBuffers(1, &line_vbo_);
  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(sizeof(glm::vec3)));
  glBindVertexArray(0);

  glGenFramebuffers(1, &msaa_fbo_);
  glGenRenderbuffers(1, &msaa_color_);
  glGenRenderbuffers(1, &msaa_depth_);
  resize(64, 64);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    *error = "the viewport's multisampled framebuffer is incomplete";
    return false;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return true;
}

void SceneRenderer::set_samples(int msaa_samples) {
  samples_ = msaa_samples;
  width_ = height_ = 0;
}

void SceneRenderer::resize(int width, int height) {
  width_ = width;
  height_ = height;
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_color_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
}

void SceneRenderer::draw_instances(Mesh& mesh, const std::vector<MeshInstance>& list) {
  if (list.empty()) return;
  glBindVertexArray(mesh.vao);
  glBindBuffer(GL_ARRAY_BUFFER, mesh.instances);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(list.size() * sizeof(MeshInstance)), list.data(),
               GL_STREAM_DRAW);
  glDrawArraysInstanced(GL_TRIANGLES, 0, mesh.vertex_count, static_cast<GLsizei>(list.size()));
}

void SceneRenderer::draw_lines(const std::vector<LineVertex>& lines) {
  if (lines.empty()) return;
  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(LineVertex)), lines.data(),
               GL_STREAM_DRAW);
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines.size()));
}

void SceneRenderer::render(const Scene& scene, int width, int height) {
  if (width < 1 || height < 1) return;
  if (width != width_ || height != height_) resize(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glViewport(0, 0, width, height);
  glClearColor(scene.clear_color.r, scene.clear_color.g, scene.clear_color.b, scene.clear_color.a);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  const glm::mat4 vp = scene.projection * scene.view;
  glUseProgram(line_program_);
  glUniformMatrix4fv(line_vp_, 1, GL_FALSE, glm::value_ptr(vp));
  draw_lines(scene.lines);

  glUseProgram(mesh_program_);
  glUniformMatrix4fv(mesh_vp_, 1, GL_FALSE, glm::value_ptr(vp));
  const glm::vec3 light = glm::normalize(glm::vec3(0.4f, 1.0f, 0.6f));
  const glm::vec3 cam = glm::normalize(glm::vec3(glm::inverse(scene.view)[2]));
  glUniform3fv(mesh_light_, 1, glm::value_ptr(light));
  glUniform3fv(mesh_camera_, 1, glm::value_ptr(cam));
  draw_instances(bone_, scene.bones);
  draw_instances(sphere_, scene.spheres);

  glDisable(GL_DEPTH_TEST);
  glUseProgram(line_program_);
  draw_lines(scene.overlay);
  glBindVertexArray(0);
  glDisable(GL_BLEND);

  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void SceneRenderer::present(int x, int y) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, width_, height_, x, y, x + width_, y + height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace mofa

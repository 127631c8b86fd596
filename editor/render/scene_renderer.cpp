#include "render/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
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

constexpr int kMaxJoints = 256;  // skin.vert's uniform block: 16 KiB, GL 3.3's guaranteed size

// The skinned vertex as skin.vert reads it.
struct SkinVertex {
  glm::vec3 position, normal;
  uint16_t joints[4];
  float weights[4];
};

}  // namespace

SceneRenderer::~SceneRenderer() {
  if (!mesh_program_) return;
  glDeleteProgram(mesh_program_);
  glDeleteProgram(line_program_);
  glDeleteProgram(skin_program_);
  glDeleteBuffers(1, &joints_ubo_);
  for (SkinnedMeshGL& m : skinned_) {
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
  }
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
  if (!gl::load_program("mesh", "mesh", &mesh_program_, error) ||
      !gl::load_program("line", "line", &line_program_, error) ||
      !gl::load_program("skin", "mesh", &skin_program_, error))
    return false;
  skin_vp_ = glGetUniformLocation(skin_program_, "u_view_projection");
  skin_light_ = glGetUniformLocation(skin_program_, "u_light_dir");
  skin_camera_ = glGetUniformLocation(skin_program_, "u_camera_dir");
  skin_color_ = glGetUniformLocation(skin_program_, "u_color");
  glUniformBlockBinding(skin_program_, glGetUniformBlockIndex(skin_program_, "Joints"), 0);
  glGenBuffers(1, &joints_ubo_);
  glBindBuffer(GL_UNIFORM_BUFFER, joints_ubo_);
  glBufferData(GL_UNIFORM_BUFFER, kMaxJoints * sizeof(glm::mat4), nullptr, GL_STREAM_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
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

SceneRenderer::SkinnedMeshGL& SceneRenderer::skinned_mesh(const std::shared_ptr<const Character>& c) {
  for (SkinnedMeshGL& m : skinned_)
    if (m.character == c) return m;
  SkinnedMeshGL m;
  m.character = c;
  const SkinnedMesh& src = c->mesh;
  std::vector<SkinVertex> v(src.num_vertices());
  for (size_t i = 0; i < v.size(); ++i) {
    v[i].position = src.positions[i];
    v[i].normal = src.normals[i];
    for (int k = 0; k < 4; ++k) v[i].joints[k] = src.joints[i][k], v[i].weights[k] = src.weights[i][k];
  }
  glGenVertexArrays(1, &m.vao);
  glGenBuffers(1, &m.vbo);
  glGenBuffers(1, &m.ibo);
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(SkinVertex)), v.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glEnableVertexAttribArray(2);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(SkinVertex), reinterpret_cast<void*>(offsetof(SkinVertex, position)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(SkinVertex), reinterpret_cast<void*>(offsetof(SkinVertex, normal)));
  glVertexAttribIPointer(2, 4, GL_UNSIGNED_SHORT, sizeof(SkinVertex), reinterpret_cast<void*>(offsetof(SkinVertex, joints)));
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, sizeof(SkinVertex), reinterpret_cast<void*>(offsetof(SkinVertex, weights)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(src.indices.size() * sizeof(uint32_t)),
               src.indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  m.index_count = static_cast<GLsizei>(src.indices.size());
  skinned_.push_back(m);
  return skinned_.back();
}

void SceneRenderer::draw_bodies(const std::vector<Body>& bodies) {
  for (SkinnedMeshGL& m : skinned_) m.used = false;
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, joints_ubo_);
  glEnable(GL_CULL_FACE);  // closed meshes: the back faces are never seen
  for (const Body& b : bodies) {
    if (!b.character || b.joints.empty() || b.joints.size() > static_cast<size_t>(kMaxJoints)) continue;
    SkinnedMeshGL& m = skinned_mesh(b.character);
    m.used = true;
    glBindBuffer(GL_UNIFORM_BUFFER, joints_ubo_);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, static_cast<GLsizeiptr>(b.joints.size() * sizeof(glm::mat4)), b.joints.data());
    glUniform4fv(skin_color_, 1, glm::value_ptr(b.color));
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_CULL_FACE);
  for (auto it = skinned_.begin(); it != skinned_.end();) {
    if (it->used) {
      ++it;
      continue;
    }
    glDeleteVertexArrays(1, &it->vao);
    glDeleteBuffers(1, &it->vbo);
    glDeleteBuffers(1, &it->ibo);
    it = skinned_.erase(it);
  }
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
  glUseProgram(skin_program_);
  glUniformMatrix4fv(skin_vp_, 1, GL_FALSE, glm::value_ptr(vp));
  glUniform3fv(skin_light_, 1, glm::value_ptr(light));
  glUniform3fv(skin_camera_, 1, glm::value_ptr(cam));
  draw_bodies(scene.bodies);
  if (!scene.front_bones.empty() || !scene.front_spheres.empty()) {
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(mesh_program_);
    draw_instances(bone_, scene.front_bones);
    draw_instances(sphere_, scene.front_spheres);
  }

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

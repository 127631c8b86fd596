#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace mofa {

void add_ground_grid(const glm::vec2& around, float half_extent, float step, int major, Scene* scene) {
  const int n = static_cast<int>(std::floor(half_extent / step));
  const glm::vec4 minor_c(0.30f, 0.31f, 0.33f, 1.0f), major_c(0.42f, 0.43f, 0.46f, 1.0f);
  const glm::vec4 x_axis(0.75f, 0.25f, 0.25f, 1.0f), z_axis(0.25f, 0.40f, 0.80f, 1.0f);
  // Centred on a major line near `around`, so the lines stay put in the world as it moves.
  const long cx = std::lround(around.x / (step * major)) * major, cz = std::lround(around.y / (step * major)) * major;
  const float x0 = (cx - n) * step, x1 = (cx + n) * step, z0 = (cz - n) * step, z1 = (cz + n) * step;
  for (int i = -n; i <= n; ++i) {
    const long gx = cx + i, gz = cz + i;  // world line indices
    const float vx = gx * step, vz = gz * step;
    scene->lines.push_back({{vx, 0, z0}, gx == 0 ? z_axis : gx % major == 0 ? major_c : minor_c});  // parallel to z
    scene->lines.push_back({{vx, 0, z1}, gx == 0 ? z_axis : gx % major == 0 ? major_c : minor_c});
    scene->lines.push_back({{x0, 0, vz}, gz == 0 ? x_axis : gz % major == 0 ? major_c : minor_c});  // parallel to x
    scene->lines.push_back({{x1, 0, vz}, gz == 0 ? x_axis : gz % major == 0 ? major_c : minor_c});
  }
}

glm::mat4 bone_matrix(const glm::vec3& a, const glm::vec3& b, float width) {
  const glm::vec3 d = b - a;
  const float len = glm::length(d);
  if (len < 1e-6f) return glm::scale(glm::translate(glm::mat4(1.0f), a), glm::vec3(0.0f));
  const glm::vec3 y = d / len;
  // Any unit vector not parallel to y completes the frame.
  const glm::vec3 helper = std::fabs(y.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 x = glm::normalize(glm::cross(helper, y));
  const glm::vec3 z = glm::cross(x, y);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(x * width, 0.0f);
  m[1] = glm::vec4(d, 0.0f);
  m[2] = glm::vec4(z * width, 0.0f);
  m[3] = glm::vec4(a, 1.0f);
  return m;
}

void add_skeleton(const Skeleton& skeleton, const Vec3* p, const Quat* r,
                  const std::vector<glm::vec4>& joint_colors, float alpha, std::vector<MeshInstance>* bones,
                  std::vector<MeshInstance>* spheres) {
  const glm::vec4 bone_c(0.78f, 0.74f, 0.66f, alpha), joint_c(0.92f, 0.62f, 0.25f, alpha);
  const int J = skeleton.num_joints();
  auto color = [&](int j) {
    glm::vec4 c = j < static_cast<int>(joint_colors.size()) ? joint_colors[j] : joint_c;
    c.a *= alpha;
    return c;
  };
  auto bone = [&](const glm::vec3& a, const glm::vec3& b) {
    const float w = std::clamp(0.13f * glm::length(b - a), 1.6f, 4.5f);
    if (bones) bones->push_back({bone_matrix(a, b, w), bone_c});
  };
  auto sphere = [&](const glm::vec3& at, float radius, const glm::vec4& c) {
    spheres->push_back({glm::scale(glm::translate(glm::mat4(1.0f), at), glm::vec3(radius)), c});
  };
  // Joints alone (over a body) are drawn smaller: dots on the body, not balls.
  const float root_r = bones ? 3.2f : 2.2f, joint_r = bones ? 2.4f : 1.7f;
  for (int j = 0; j < J; ++j) {
    if (skeleton.parents[j] >= 0) bone(p[skeleton.parents[j]], p[j]);
    sphere(p[j], j == 0 ? root_r : joint_r, color(j));
    if (skeleton.has_end_site[j]) {
      const glm::vec3 tip = p[j] + r[j] * skeleton.end_sites[j];
      bone(p[j], tip);
    }
  }
}

}  // namespace mofa

#include "viewport/rotate_gizmo.h"

#include <algorithm>
#include <cmath>

namespace mofa {
namespace {

constexpr float kPi = 3.14159265358979f;

Vec3 unit(int i) { return {i == 0 ? 1.0f : 0.0f, i == 1 ? 1.0f : 0.0f, i == 2 ? 1.0f : 0.0f}; }

float segment_distance(const glm::vec2& p, const glm::vec2& a, const glm::vec2& b) {
  const glm::vec2 ab = b - a;
  const float t = std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-6f), 0.0f, 1.0f);
  return glm::length(p - (a + t * ab));
}

}  // namespace

Vec3 RotateGizmo::axis(int i) const { return frame * unit(i); }

RotateGizmo make_rotate_gizmo(const OrbitCamera& camera, const glm::vec2& viewport, const Vec3& centre,
                              const Quat& frame) {
  RotateGizmo g;
  g.camera = camera;
  g.viewport = viewport;
  g.centre = centre;
  g.frame = frame;
  // World size of a pixel at the centre's depth, as OrbitCamera::pan has it.
  const float depth = std::max(-(camera.view() * glm::vec4(centre, 1.0f)).z, camera.near_plane);
  g.radius = kGizmoRadiusPx * 2.0f * depth * std::tan(camera.fov_y * 0.5f) / std::max(viewport.y, 1.0f);
  return g;
}

std::vector<Vec3> gizmo_ring(const RotateGizmo& g, int axis, int segments) {
  // The next two axes in cyclic order: a positive turn about `axis` takes u to v.
  const Vec3 u = g.axis((axis + 1) % 3), v = g.axis((axis + 2) % 3);
  std::vector<Vec3> ring(segments);
  for (int s = 0; s < segments; ++s) {
    const float t = 2.0f * kPi * s / segments;
    ring[s] = g.centre + g.radius * (std::cos(t) * u + std::sin(t) * v);
  }
  return ring;
}

bool in_front(const RotateGizmo& g, const Vec3& p) {
  return glm::dot(p - g.centre, g.camera.position() - g.centre) >= 0.0f;
}

int pick_ring(const RotateGizmo& g, const glm::vec2& mouse) {
  int best[2] = {-1, -1};  // near halves, far halves
  float best_d[2] = {kGizmoPickPx, kGizmoPickPx};
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<Vec3> ring = gizmo_ring(g, axis);
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vec3 p = ring[i], q = ring[(i + 1) % ring.size()];
      glm::vec2 a, b;
      if (!g.camera.to_screen(p, g.viewport.x, g.viewport.y, &a) ||
          !g.camera.to_screen(q, g.viewport.x, g.viewport.y, &b))
        continue;
      const int side = in_front(g, 0.5f * (p + q)) ? 0 : 1;
      const float d = segment_distance(mouse, a, b);
      if (d < best_d[side]) best_d[side] = d, best[side] = axis;
    }
  }
  return best[0] >= 0 ? best[0] : best[1];
}

float drag_angle(const RotateGizmo& g, int axis, const glm::vec2& from, const glm::vec2& to) {
  glm::vec2 c;
  if (!g.camera.to_screen(g.centre, g.viewport.x, g.viewport.y, &c)) return 0.0f;
  // Angles with y up, so counter-clockwise on screen is positive.
  const float a0 = std::atan2(c.y - from.y, from.x - c.x), a1 = std::atan2(c.y - to.y, to.x - c.x);
  float d = a1 - a0;
  if (d > kPi) d -= 2.0f * kPi;
  if (d <= -kPi) d += 2.0f * kPi;
  const bool faces_camera = glm::dot(g.axis(axis), g.camera.position() - g.centre) >= 0.0f;
  return faces_camera ? d : -d;
}

Quat turn_local(const Quat& local, int axis, float radians) {
  return quat_from_axis_angle(unit(axis), radians) * local;
}

}  // namespace mofa

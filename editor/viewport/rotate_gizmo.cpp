#include "viewport/rotate_gizmo.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  const Vec3 to_eye = glm::normalize(g.camera.position() - g.centre);
  // Per ring: pixels to the mouse (with its edge-on handicap) and how far towards the eye it passes there.
  float dist[3], nearness[3];
  for (int axis = 0; axis < 3; ++axis) {
    const float edge_on = kGizmoEdgeOnPx * (1.0f - std::fabs(glm::dot(g.axis(axis), to_eye)));
    const std::vector<Vec3> ring = gizmo_ring(g, axis);
    std::vector<float> d(ring.size(), std::numeric_limits<float>::max()), n(ring.size(), -1.0f);
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vec3 p = ring[i], q = ring[(i + 1) % ring.size()];
      glm::vec2 a, b;
      if (!g.camera.to_screen(p, g.viewport.x, g.viewport.y, &a) ||
          !g.camera.to_screen(q, g.viewport.x, g.viewport.y, &b))
        continue;
      d[i] = segment_distance(mouse, a, b) + edge_on;
      n[i] = glm::dot(0.5f * (p + q) - g.centre, to_eye) / g.radius;  // in [-1, 1]
    }
    dist[axis] = *std::min_element(d.begin(), d.end());
    // An edge-on ring's near and far halves lie on one line: the near one shows.
    nearness[axis] = -1.0f;
    for (size_t i = 0; i < ring.size(); ++i)
      if (d[i] <= dist[axis] + 1.0f) nearness[axis] = std::max(nearness[axis], n[i]);
  }
  int nearest = -1;
  for (int axis = 0; axis < 3; ++axis)
    if (dist[axis] <= kGizmoPickPx && (nearest < 0 || dist[axis] < dist[nearest])) nearest = axis;
  int best = nearest;
  for (int axis = 0; nearest >= 0 && axis < 3; ++axis)
    if (dist[axis] <= kGizmoPickPx && dist[axis] < dist[nearest] + kGizmoTiePx &&
        nearness[axis] > nearness[best])
      best = axis;
  return best;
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

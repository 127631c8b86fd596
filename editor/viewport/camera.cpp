#include "viewport/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace mofa {

glm::vec3 OrbitCamera::position() const {
  const glm::vec3 back(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  return target + back * distance;
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(position(), target, glm::vec3(0, 1, 0)); }

glm::mat4 OrbitCamera::projection(float aspect) const {
  return glm::perspective(fov_y, std::max(aspect, 1e-3f), near_plane, far_plane);
}

void OrbitCamera::orbit(float d_yaw, float d_pitch) {
  constexpr float kLimit = 1.5533f;  // 89 degrees: lookAt degenerates at the pole
  // 15 degrees below the horizon at most: further under, the ground hides
  // the body and a fast drag loses the view.
  constexpr float kBelow = -0.2618f;
  yaw += d_yaw;
  pitch = std::clamp(pitch + d_pitch, kBelow, kLimit);
}

void OrbitCamera::pan(float dx, float dy, float height) {
  const glm::mat4 inv = glm::inverse(view());
  const glm::vec3 right(inv[0]), up(inv[1]);
  // World size of one pixel at the target's depth.
  const float per_pixel = 2.0f * distance * std::tan(fov_y * 0.5f) / std::max(height, 1.0f);
  target += (-dx * right + dy * up) * per_pixel;
}

void OrbitCamera::zoom(float steps) { distance = std::clamp(distance * std::pow(0.85f, steps), 10.0f, 15000.0f); }

void OrbitCamera::frame(const glm::vec3& lo, const glm::vec3& hi, float aspect) {
  target = 0.5f * (lo + hi);
  // At least 1.2 m across, so one pose is not framed from centimetres away.
  const glm::vec3 half = glm::max(0.5f * (hi - lo), glm::vec3(60.0f));
  auto fits = [&](float d) {
    distance = d;
    const glm::mat4 vp = projection(aspect) * view();
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 c = target + glm::vec3(i & 1 ? half.x : -half.x, i & 2 ? half.y : -half.y, i & 4 ? half.z : -half.z);
      const glm::vec4 p = vp * glm::vec4(c, 1.0f);
      if (p.w <= near_plane || std::fabs(p.x / p.w) > 0.92f || std::fabs(p.y / p.w) > 0.92f) return false;
    }
    return true;
  };
  // The bounding sphere always fits; search down to the closest distance that still does.
  float far = glm::length(half) / std::sin(fov_y * 0.5f * std::min(1.0f, aspect)) + near_plane, close = 10.0f;
  for (int i = 0; i < 24; ++i) {
    const float mid = 0.5f * (far + close);
    (fits(mid) ? far : close) = mid;
  }
  distance = std::clamp(far, 10.0f, 15000.0f);
}

void OrbitCamera::set_view(View v) {
  switch (v) {
    case View::kFront: yaw = 0.0f, pitch = 0.0f; break;
    case View::kSide: yaw = 1.5708f, pitch = 0.0f; break;
    case View::kTop: yaw = 0.0f, pitch = 1.5533f; break;
  }
}

Ray OrbitCamera::ray(float x, float y, float width, float height) const {
  const float aspect = width / std::max(height, 1.0f);
  const glm::mat4 inv = glm::inverse(projection(aspect) * view());
  const float nx = 2.0f * x / std::max(width, 1.0f) - 1.0f, ny = 1.0f - 2.0f * y / std::max(height, 1.0f);
  glm::vec4 a = inv * glm::vec4(nx, ny, -1.0f, 1.0f), b = inv * glm::vec4(nx, ny, 1.0f, 1.0f);
  a /= a.w;
  b /= b.w;
  return {glm::vec3(a), glm::normalize(glm::vec3(b - a))};
}

bool OrbitCamera::to_screen(const glm::vec3& p, float width, float height, glm::vec2* out) const {
  const glm::vec4 c = projection(width / std::max(height, 1.0f)) * view() * glm::vec4(p, 1.0f);
  if (c.w <= 0.0f) return false;
  *out = {(c.x / c.w + 1.0f) * 0.5f * width, (1.0f - c.y / c.w) * 0.5f * height};
  return true;
}

float ray_sphere(const Ray& ray, const glm::vec3& centre, float radius) {
  const glm::vec3 oc = ray.origin - centre;
  const float b = glm::dot(oc, ray.direction), c = glm::dot(oc, oc) - radius * radius;
  const float disc = b * b - c;
  if (disc < 0.0f) return -1.0f;
  const float s = std::sqrt(disc);
  const float t = -b - s;
  return t >= 0.0f ? t : (-b + s >= 0.0f ? 0.0f : -1.0f);  // inside the sphere counts as a hit at 0
}

bool ray_ground(const Ray& ray, glm::vec3* hit) {
  if (std::fabs(ray.direction.y) < 1e-6f) return false;
  const float t = -ray.origin.y / ray.direction.y;
  if (t < 0.0f) return false;
  *hit = ray.origin + t * ray.direction;
  return true;
}

}  // namespace mofa

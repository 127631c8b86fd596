// Orbit camera of the viewport: turns about a target point, y up, cm.
// Pure math (no GL), so picking and framing are unit-tested.
#pragma once

#include <glm/glm.hpp>

namespace mofa {

struct Ray {
  glm::vec3 origin{0.0f}, direction{0.0f, 0.0f, -1.0f};  // direction is unit
};

struct OrbitCamera {
  glm::vec3 target{0.0f, 90.0f, 0.0f};
  float yaw = 0.6f;     // radians about +y; 0 looks along -z (from +z towards the origin)
  float pitch = 0.35f;  // radians above the horizon
  float distance = 380.0f;
  float fov_y = 0.7854f;  // 45 degrees
  float near_plane = 5.0f, far_plane = 20000.0f;

  glm::vec3 position() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;

  void orbit(float d_yaw, float d_pitch);  // pitch kept inside [-15, 89] degrees
  // Moves the target in the view plane by a screen drag of (dx, dy) pixels
  // in a viewport `height` pixels tall, so the grabbed point follows the mouse.
  void pan(float dx, float dy, float height);
  void zoom(float steps);  // > 0 closer; each step 15%
  // Looks at the centre of the box from the current direction, as close as
  // the whole box (at least 1.2 m across) stays in a view of that aspect.
  void frame(const glm::vec3& lo, const glm::vec3& hi, float aspect);
  enum class View { kFront, kSide, kTop };
  void set_view(View v);

  // The ray through pixel (x, y) of a width x height viewport, y down.
  Ray ray(float x, float y, float width, float height) const;
  // The pixel (y down) where world point p appears; false behind the camera.
  bool to_screen(const glm::vec3& p, float width, float height, glm::vec2* out) const;
};

// Distance along the ray to the sphere's first hit, or < 0 for a miss.
float ray_sphere(const Ray& ray, const glm::vec3& centre, float radius);

// The ray's hit on the ground plane y = 0; false when it points away.
bool ray_ground(const Ray& ray, glm::vec3* hit);

}  // namespace mofa

#include "viewport/camera.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

namespace mofa {
namespace {

glm::vec3 project(const OrbitCamera& c, const glm::vec3& p, float w, float h) {
  const glm::vec4 clip = c.projection(w / h) * c.view() * glm::vec4(p, 1.0f);
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return {(ndc.x + 1.0f) * 0.5f * w, (1.0f - ndc.y) * 0.5f * h, ndc.z};
}

TEST(OrbitCamera, CentreRayHitsTheTarget) {
  OrbitCamera c;
  c.target = {10, 50, -30};
  c.yaw = 0.9f;
  c.pitch = 0.4f;
  const Ray r = c.ray(400, 300, 800, 600);
  const glm::vec3 to_target = glm::normalize(c.target - r.origin);
  EXPECT_GT(glm::dot(r.direction, to_target), 0.99999f);
}

TEST(OrbitCamera, RayAndProjectionAgree) {
  OrbitCamera c;
  const glm::vec3 p(35, 120, 80);
  const glm::vec3 s = project(c, p, 800, 600);
  const Ray r = c.ray(s.x, s.y, 800, 600);
  EXPECT_GE(ray_sphere(r, p, 0.5f), 0.0f);
  EXPECT_LT(ray_sphere(c.ray(s.x + 40, s.y, 800, 600), p, 0.5f), 0.0f);
}

TEST(OrbitCamera, PanKeepsTheGrabbedPointUnderTheMouse) {
  OrbitCamera c;
  const glm::vec3 before = project(c, c.target, 800, 600);
  const glm::vec3 grabbed = c.target;
  c.pan(50, -20, 600);
  const glm::vec3 after = project(c, grabbed, 800, 600);
  EXPECT_NEAR(after.x - before.x, 50.0f, 0.5f);
  EXPECT_NEAR(after.y - before.y, -20.0f, 0.5f);
}

TEST(OrbitCamera, FrameShowsTheWholeBox) {
  OrbitCamera c;
  const glm::vec3 lo(-300, 0, 100), hi(250, 180, 900);
  c.frame(lo, hi, 800.0f / 600.0f);
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    const glm::vec3 s = project(c, corner, 800, 600);
    EXPECT_GT(s.x, 0.0f);
    EXPECT_LT(s.x, 800.0f);
    EXPECT_GT(s.y, 0.0f);
    EXPECT_LT(s.y, 600.0f);
  }
  // And no farther than needed: 20% closer, some corner leaves the view.
  c.distance *= 0.8f;
  bool outside = false;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    const glm::vec3 s = project(c, corner, 800, 600);
    outside = outside || s.x < 0.0f || s.x > 800.0f || s.y < 0.0f || s.y > 600.0f;
  }
  EXPECT_TRUE(outside);
}

TEST(OrbitCamera, PitchStaysOffThePoles) {
  OrbitCamera c;
  c.orbit(0.0f, 10.0f);
  EXPECT_LT(c.pitch, 1.5708f);
  const glm::mat4 v = c.view();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(std::isfinite(v[i][j]));
}

TEST(OrbitCamera, AFastUpwardDragStopsShortOfGroundLevel) {
  OrbitCamera c;
  c.orbit(0.0f, -3.0f);  // far past the horizon
  EXPECT_LT(c.pitch, 0.0f);
  EXPECT_GT(c.pitch, -0.27f);
  EXPECT_GT(c.position().y, c.target.y - 0.27f * c.distance);  // at most ~15 degrees under the target
}

TEST(RaySphere, KnownDistances) {
  const Ray r{{0, 0, 0}, {0, 0, -1}};
  EXPECT_NEAR(ray_sphere(r, {0, 0, -10}, 2), 8.0f, 1e-5f);
  EXPECT_LT(ray_sphere(r, {0, 3, -10}, 2), 0.0f);
  EXPECT_LT(ray_sphere(r, {0, 0, 10}, 2), 0.0f);  // behind
  EXPECT_EQ(ray_sphere(r, {0, 0, 0}, 2), 0.0f);   // inside
  glm::vec3 hit;
  EXPECT_TRUE(ray_ground({{0, 100, 0}, glm::normalize(glm::vec3(1, -1, 0))}, &hit));
  EXPECT_NEAR(hit.x, 100.0f, 1e-3f);
  EXPECT_FALSE(ray_ground({{0, 100, 0}, {0, 1, 0}}, &hit));
}

}  // namespace
}  // namespace mofa

#include "viewport/rotate_gizmo.h"

#include <gtest/gtest.h>

#include <cmath>

#include "skeleton/skeleton.h"

namespace mofa {
namespace {

const glm::vec2 kView(800, 600);

glm::vec2 screen(const RotateGizmo& g, const Vec3& p) {
  glm::vec2 s;
  EXPECT_TRUE(g.camera.to_screen(p, kView.x, kView.y, &s));
  return s;
}

// A gizmo whose Z axis points at the camera (towards = true) or away from it.
RotateGizmo z_facing(const OrbitCamera& cam, const Vec3& centre, bool towards) {
  const Vec3 to_eye = glm::normalize(cam.position() - centre);
  return make_rotate_gizmo(cam, kView, centre, quat_between(Vec3(0, 0, 1), towards ? to_eye : -to_eye));
}

float degrees(float radians) { return radians * 57.2957795f; }

TEST(RotateGizmo, RingsKeepTheirScreenSizeAtAnyDistance) {
  OrbitCamera cam;
  for (float distance : {150.0f, 380.0f, 2000.0f}) {
    cam.distance = distance;
    const RotateGizmo g = z_facing(cam, cam.target, true);
    const glm::vec2 c = screen(g, g.centre);
    for (const Vec3& p : gizmo_ring(g, 2))
      EXPECT_NEAR(glm::length(screen(g, p) - c), kGizmoRadiusPx, 0.5f) << distance;
  }
}

TEST(RotateGizmo, PicksTheRingUnderTheMouse) {
  OrbitCamera cam;
  const RotateGizmo g = z_facing(cam, cam.target + Vec3(20, -10, 5), true);
  const glm::vec2 c = screen(g, g.centre);
  // Z faces the camera, so its ring is a circle and X's and Y's are edge-on
  // lines through the centre, along the screen images of Y and X.
  const glm::vec2 x_dir = glm::normalize(screen(g, g.centre + g.axis(0) * g.radius * 0.5f) - c);
  const glm::vec2 y_dir = glm::normalize(screen(g, g.centre + g.axis(1) * g.radius * 0.5f) - c);
  const glm::vec2 between = glm::normalize(x_dir + y_dir);
  EXPECT_EQ(pick_ring(g, c + between * (kGizmoRadiusPx + 4.0f)), 2);
  EXPECT_EQ(pick_ring(g, c + between * (kGizmoRadiusPx + 12.0f)), -1);
  EXPECT_EQ(pick_ring(g, c + between * 40.0f), -1);
  EXPECT_EQ(pick_ring(g, c + y_dir * 35.0f), 0);
  EXPECT_EQ(pick_ring(g, c + x_dir * 35.0f), 1);
}

TEST(RotateGizmo, WhereRingsCrossOnScreenTheNearOneIsPicked) {
  OrbitCamera cam;
  const RotateGizmo g =
      make_rotate_gizmo(cam, kView, cam.target, quat_from_euler(Vec3(0.2f, 0.5f, -0.3f), EulerOrder{}));
  int crossings = 0;
  for (int near_axis = 0; near_axis < 3; ++near_axis)
    for (int far_axis = 0; far_axis < 3; ++far_axis) {
      if (near_axis == far_axis) continue;
      for (const Vec3& p : gizmo_ring(g, near_axis, 720)) {
        if (!in_front(g, p)) continue;
        for (const Vec3& q : gizmo_ring(g, far_axis, 720)) {
          if (in_front(g, q) || glm::length(screen(g, p) - screen(g, q)) > 0.5f) continue;
          EXPECT_EQ(pick_ring(g, screen(g, p)), near_axis);
          ++crossings;
        }
      }
    }
  EXPECT_GT(crossings, 0);  // the view shows some
}

// In front view the X ring, edge-on, is a line through the joint that meets
// the Z ring's circle at its top and bottom. Below the camera's height the
// circle's lower half is its far one, so the line's near points there won
// over the circle the mouse was on (above it, at the top).
TEST(RotateGizmo, InFrontViewTheCircleWinsWhereTheEdgeOnRingMeetsIt) {
  OrbitCamera cam;
  cam.set_view(OrbitCamera::View::kFront);
  for (const Vec3& joint : {Vec3(10, 45, 0), Vec3(5, 10, 0), Vec3(-20, 160, 0)}) {  // knee, ankle, head
    const RotateGizmo g = make_rotate_gizmo(cam, kView, joint, Quat(1, 0, 0, 0));
    const glm::vec2 c = screen(g, g.centre);
    int near_the_line = 0;
    for (const Vec3& p : gizmo_ring(g, 2, 720)) {
      const glm::vec2 s = screen(g, p);
      if (std::fabs(s.x - c.x) > 10.0f) continue;  // within 10 px of where the line meets the circle
      EXPECT_EQ(pick_ring(g, s), 2) << joint.y << " at " << s.x - c.x << ", " << s.y - c.y;
      ++near_the_line;
    }
    EXPECT_GT(near_the_line, 20);
  }
  // The line itself is still picked along its length, within a narrower reach.
  const RotateGizmo g = make_rotate_gizmo(cam, kView, Vec3(0, 45, 0), Quat(1, 0, 0, 0));
  const glm::vec2 c = screen(g, g.centre);
  EXPECT_EQ(pick_ring(g, c + glm::vec2(0, 35)), 0);
  EXPECT_EQ(pick_ring(g, c + glm::vec2(kGizmoPickPx - kGizmoEdgeOnPx - 1.0f, 35)), 0);
  EXPECT_EQ(pick_ring(g, c + glm::vec2(kGizmoPickPx - 1.0f, 35)), -1);
}

TEST(RotateGizmo, AQuarterTurnOfTheMouseIsAQuarterTurnSignedByTheAxisFacing) {
  OrbitCamera cam;
  for (bool towards : {true, false}) {
    const RotateGizmo g = z_facing(cam, cam.target, towards);
    const glm::vec2 c = screen(g, g.centre);
    // Right of the centre to above it: counter-clockwise on screen.
    const float a = degrees(drag_angle(g, 2, c + glm::vec2(70, 0), c + glm::vec2(0, -70)));
    EXPECT_NEAR(a, towards ? 90.0f : -90.0f, 0.5f);
  }
}

TEST(RotateGizmo, TheRingTurnsWithTheMouse) {
  // Whichever way the axis points, dragging from a ring point to where a
  // turn of +60 degrees about the axis takes it measures +60 degrees.
  OrbitCamera cam;
  for (bool towards : {true, false}) {
    const RotateGizmo g = z_facing(cam, cam.target, towards);
    const Vec3 p0 = gizmo_ring(g, 2)[0];
    const Vec3 p1 = g.centre + quat_from_axis_angle(g.axis(2), glm::radians(60.0f)) * (p0 - g.centre);
    EXPECT_NEAR(degrees(drag_angle(g, 2, screen(g, p0), screen(g, p1))), 60.0f, 0.5f) << towards;
  }
}

TEST(RotateGizmo, TurningALocalRotationTurnsTheChildAboutTheWorldAxis) {
  // root -> elbow -> hand, both parents turned, so the parent frame is not the world's.
  Skeleton sk;
  sk.names = {"root", "elbow", "hand"};
  sk.parents = {-1, 0, 1};
  sk.offsets = {Vec3(0), Vec3(0, 10, 0), Vec3(12, 0, 0)};
  sk.end_sites.assign(3, Vec3(0));
  sk.has_end_site.assign(3, 0);
  std::vector<Quat> local = {quat_from_euler(Vec3(0.3f, -0.5f, 0.9f), EulerOrder{}),
                             quat_from_euler(Vec3(-0.7f, 0.2f, 0.4f), EulerOrder{}), Quat(1, 0, 0, 0)};
  std::vector<Vec3> p(3), p2(3);
  std::vector<Quat> r(3);
  forward_kinematics(sk, local.data(), Vec3(5, 90, -3), p.data(), r.data());
  const RotateGizmo g = make_rotate_gizmo(OrbitCamera{}, kView, p[1], r[0]);
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<Quat> turned = local;
    turned[1] = turn_local(local[1], axis, glm::radians(35.0f));
    forward_kinematics(sk, turned.data(), Vec3(5, 90, -3), p2.data(), nullptr);
    const Vec3 expected = p[1] + quat_from_axis_angle(g.axis(axis), glm::radians(35.0f)) * (p[2] - p[1]);
    EXPECT_LT(glm::length(p2[2] - expected), 1e-3f) << axis;
    EXPECT_LT(glm::length(p2[1] - p[1]), 1e-4f) << axis;  // the joint itself stays put
  }
}

}  // namespace
}  // namespace mofa

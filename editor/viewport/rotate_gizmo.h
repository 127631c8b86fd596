// The viewport's rotate widget as plain math (no GL, no ImGui), so it is
// unit-tested: three rings about a joint, one per axis of the frame its
// rotation is turned in, a constant size on screen; which ring the mouse is
// on; the angle a drag turns; the local rotation that turn gives.
#pragma once

#include <vector>

#include "math/rotation.h"
#include "viewport/camera.h"

namespace mofa {

constexpr float kGizmoRadiusPx = 70.0f;  // a ring's radius on screen
constexpr float kGizmoPickPx = 7.0f;     // how near the mouse must pass to grab a ring
constexpr float kGizmoEdgeOnPx = 3.0f;   // counted on top for a ring seen edge-on (pick_ring)
constexpr float kGizmoTiePx = 2.0f;      // rings nearer to each other than this tie (pick_ring)

struct RotateGizmo {
  OrbitCamera camera;
  glm::vec2 viewport{1.0f};  // pixels, as camera.ray and to_screen take them
  Vec3 centre{0.0f};         // the joint, world cm
  // The frame the axes live in: the parent's global rotation (identity for
  // the root), because FK turns a joint's local rotation by its parent's.
  Quat frame{1, 0, 0, 0};
  float radius = 1.0f;  // world cm that look kGizmoRadiusPx at the centre's depth

  Vec3 axis(int i) const;  // world direction of axis i: 0 X, 1 Y, 2 Z
};

RotateGizmo make_rotate_gizmo(const OrbitCamera& camera, const glm::vec2& viewport, const Vec3& centre,
                              const Quat& frame);

// Ring `axis` as world points around it; the last point joins the first.
std::vector<Vec3> gizmo_ring(const RotateGizmo& g, int axis, int segments = 64);

// On the camera's side of the plane through the centre facing it: the
// near half of each ring, drawn bright and picked first.
bool in_front(const RotateGizmo& g, const Vec3& p);

// The axis whose ring passes nearest the pixel `mouse` (y down), within
// kGizmoPickPx. A ring counts up to kGizmoEdgeOnPx further the more it is
// seen edge-on: a line through the joint is rarely what the mouse means
// where it meets a ring that faces the camera (in front view the X and Z
// rings meet at the bottom, at one depth). Among rings within kGizmoTiePx
// of the nearest, the one passing nearer the eye wins: where a near half
// crosses a far one, the eye reads the far one as behind. -1 for none.
int pick_ring(const RotateGizmo& g, const glm::vec2& mouse);

// Radians about `axis` for the mouse moving from `from` to `to`: the change
// of its angle around the projected centre, in (-pi, pi], signed so the ring
// turns with the mouse (counter-clockwise on screen is positive for an axis
// pointing at the camera, negative for one pointing away). Sum the steps of
// a drag for turns past half a circle.
float drag_angle(const RotateGizmo& g, int axis, const glm::vec2& from, const glm::vec2& to);

// `local` turned by `radians` about `axis` of its parent's frame: FK
// composes global = parent * local, so the turn multiplies from the left.
Quat turn_local(const Quat& local, int axis, float radians);

}  // namespace mofa

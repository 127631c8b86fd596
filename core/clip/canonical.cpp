// canonicalize(): one rigid motion of the whole clip (a turn about the
// vertical through frame 0's root, then a shift), so the motion itself and
// every local rotation below the root are untouched.
#include <algorithm>

#include "clip/clip_ops.h"
#include "clip/heading.h"

namespace mofa {

void canonicalize(Clip* clip) {
  if (clip->num_frames <= 0 || clip->num_joints() == 0) return;
  const float h0 = heading_of(clip->skeleton, heading_axis(clip->skeleton), clip->frame_rotations(0));
  const Quat turn = quat_from_yaw(-h0);
  const Vec3 origin(clip->root_positions[0].x, 0.0f, clip->root_positions[0].z);
  for (int f = 0; f < clip->num_frames; ++f) {
    Quat& root = clip->frame_rotations(f)[0];
    root = glm::normalize(turn * root);
    clip->root_positions[f] = turn * (clip->root_positions[f] - origin);
  }
  // A turn about Y keeps heights, so the lowest joint can be found afterwards.
  std::vector<Vec3> p(clip->num_joints());
  forward_kinematics(clip->skeleton, clip->frame_rotations(0), clip->root_positions[0], p.data(), nullptr);
  float lowest = p[0].y;
  for (const Vec3& v : p) lowest = std::min(lowest, v.y);
  for (Vec3& r : clip->root_positions) r.y -= lowest;
  // Frame 0's root is exactly at the origin in x/z, not merely to rounding.
  clip->root_positions[0].x = 0.0f;
  clip->root_positions[0].z = 0.0f;
}

}  // namespace mofa

// A motion clip: a skeleton plus per-frame local joint rotations and the
// root's translation. Everything downstream (representation, training,
// editor, export) works on this; BVH is only one way in and out.
#pragma once

#include <vector>

#include "skeleton/skeleton.h"

namespace mofa {

struct Clip {
  Skeleton skeleton;
  float fps = 30.0f;
  int num_frames = 0;
  std::vector<Quat> rotations;       // [frame * J + joint], local to parent
  std::vector<Vec3> root_positions;  // [frame], cm, in the world frame

  int num_joints() const { return skeleton.num_joints(); }
  const Quat* frame_rotations(int f) const { return rotations.data() + static_cast<size_t>(f) * num_joints(); }
  Quat* frame_rotations(int f) { return rotations.data() + static_cast<size_t>(f) * num_joints(); }
  float duration_s() const { return num_frames > 0 ? (num_frames - 1) / fps : 0.0f; }
  bool valid(std::string* why = nullptr) const;  // sizes agree, finite values
};

// Global joint positions of every frame: [frame * J + joint], cm.
std::vector<Vec3> clip_joint_positions(const Clip& clip);

}  // namespace mofa

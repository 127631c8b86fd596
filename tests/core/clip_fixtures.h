// Synthetic skeletons and clips for the clip-op tests: a world-aligned
// T-pose rig (CMU/Mixamo style names), a rig with Bandai-Namco's offsets and
// mirrored limb frames, and random poses.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa::test {

inline void add_joint(Skeleton* s, const std::string& name, const std::string& parent, Vec3 offset,
                      bool end = false, Vec3 end_site = Vec3(0.0f)) {
  s->names.push_back(name);
  s->parents.push_back(parent.empty() ? -1 : s->find(parent));
  s->offsets.push_back(offset);
  s->end_sites.push_back(end_site);
  s->has_end_site.push_back(end ? 1 : 0);
}

// Faces +Z, Y up, left = +X, every joint frame aligned with the world.
inline Skeleton world_aligned_skeleton() {
  Skeleton s;
  add_joint(&s, "Hips", "", Vec3(0, 95, 0));
  add_joint(&s, "LeftUpLeg", "Hips", Vec3(9, -4, 0));
  add_joint(&s, "LeftLeg", "LeftUpLeg", Vec3(0, -42, 1));
  add_joint(&s, "LeftFoot", "LeftLeg", Vec3(0, -40, -2));
  add_joint(&s, "LeftToeBase", "LeftFoot", Vec3(0, -7, 13), true, Vec3(0, 0, 5));
  add_joint(&s, "RightUpLeg", "Hips", Vec3(-9, -4, 0));
  add_joint(&s, "RightLeg", "RightUpLeg", Vec3(0, -42, 1));
  add_joint(&s, "RightFoot", "RightLeg", Vec3(0, -40, -2));
  add_joint(&s, "RightToeBase", "RightFoot", Vec3(0, -7, 13), true, Vec3(0, 0, 5));
  add_joint(&s, "Spine", "Hips", Vec3(0, 12, -1));
  add_joint(&s, "Chest", "Spine", Vec3(0, 14, 1));
  add_joint(&s, "Neck", "Chest", Vec3(0, 20, 0));
  add_joint(&s, "Head", "Neck", Vec3(0, 9, 2), true, Vec3(0, 15, 0));
  add_joint(&s, "LeftShoulder", "Chest", Vec3(4, 17, 0));
  add_joint(&s, "LeftArm", "LeftShoulder", Vec3(12, 0, 0));
  add_joint(&s, "LeftForeArm", "LeftArm", Vec3(27, 0, 0));
  add_joint(&s, "LeftHand", "LeftForeArm", Vec3(24, 0, 0), true, Vec3(8, 0, 0));
  add_joint(&s, "RightShoulder", "Chest", Vec3(-4, 17, 0));
  add_joint(&s, "RightArm", "RightShoulder", Vec3(-12, 0, 0));
  add_joint(&s, "RightForeArm", "RightArm", Vec3(-27, 0, 0));
  add_joint(&s, "RightHand", "RightForeArm", Vec3(-24, 0, 0), true, Vec3(-8, 0, 0));
  return s;
}

// Bandai-Namco's offsets (after collapsing joint_Root): bones along local
// +-X, Hips' left along local -Y, Chest's along +Z; zero end sites.
inline Skeleton bandai_like_skeleton() {
  Skeleton s;
  add_joint(&s, "Hips", "", Vec3(0.0f, 93.3f, 0.0f));
  add_joint(&s, "Spine", "Hips", Vec3(15.7357f, 0, 0));
  add_joint(&s, "Chest", "Spine", Vec3(8.98455f, -0.406207f, 0));
  add_joint(&s, "Neck", "Chest", Vec3(16.3773f, 0, 0));
  add_joint(&s, "Head", "Neck", Vec3(6.45672f, 0, 0), true);
  add_joint(&s, "Shoulder_L", "Chest", Vec3(12.9942f, -0.242716f, 4.98039f));
  add_joint(&s, "UpperArm_L", "Shoulder_L", Vec3(5.34809f, 0, 0));
  add_joint(&s, "LowerArm_L", "UpperArm_L", Vec3(24.3286f, 1.87007e-05f, 0));
  add_joint(&s, "Hand_L", "LowerArm_L", Vec3(22.2916f, 0, 0), true);
  add_joint(&s, "Shoulder_R", "Chest", Vec3(12.9945f, -0.242716f, -4.98039f));
  add_joint(&s, "UpperArm_R", "Shoulder_R", Vec3(-5.34813f, 0, 0));
  add_joint(&s, "LowerArm_R", "UpperArm_R", Vec3(-24.3289f, 0.000322201f, 0));
  add_joint(&s, "Hand_R", "LowerArm_R", Vec3(-22.2915f, -0.000108084f, 0), true);
  add_joint(&s, "UpperLeg_L", "Hips", Vec3(-2.19248f, -6.46944f, 0));
  add_joint(&s, "LowerLeg_L", "UpperLeg_L", Vec3(39.0811f, 0, -1.23785e-05f));
  add_joint(&s, "Foot_L", "LowerLeg_L", Vec3(40.9854f, 0, -1.26872e-05f));
  add_joint(&s, "Toes_L", "Foot_L", Vec3(11.7543f, 0, 0), true);
  add_joint(&s, "UpperLeg_R", "Hips", Vec3(-2.19251f, 6.46944f, 0));
  add_joint(&s, "LowerLeg_R", "UpperLeg_R", Vec3(-39.0811f, -0.00228153f, -0.0401928f));
  add_joint(&s, "Foot_R", "LowerLeg_R", Vec3(-40.9854f, 0, 0));
  add_joint(&s, "Toes_R", "Foot_R", Vec3(-11.7543f, 0, 0), true);
  return s;
}

// The same rig with its whole rest pose turned about Y: no axis flip is a
// mirror of it any more, only the plane turned with it.
inline Skeleton turned_skeleton(const Skeleton& in, float yaw) {
  Skeleton s = in;
  const Quat q = quat_from_yaw(yaw);
  for (Vec3& o : s.offsets) o = q * o;
  for (Vec3& e : s.end_sites) e = q * e;
  return s;
}

inline Clip still_clip(const Skeleton& s, int frames, float fps = 30.0f) {
  Clip c;
  c.skeleton = s;
  c.fps = fps;
  c.num_frames = frames;
  c.rotations.assign(static_cast<size_t>(frames) * s.num_joints(), Quat(1, 0, 0, 0));
  c.root_positions.assign(frames, s.offsets[0]);
  return c;
}

inline Quat random_rotation(std::mt19937& rng, float max_angle) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Vec3 axis;
  do {
    axis = Vec3(u(rng), u(rng), u(rng));
  } while (glm::length(axis) < 0.1f || glm::length(axis) > 1.0f);
  return quat_from_axis_angle(glm::normalize(axis), max_angle * u(rng));
}

// Independent random rotations (up to max_angle about random axes) and a
// random root path; not smooth, which the ops must not need.
inline Clip random_clip(const Skeleton& s, int frames, unsigned seed, float max_angle = 3.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-300.0f, 300.0f);
  Clip c = still_clip(s, frames);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < s.num_joints(); ++j) c.frame_rotations(f)[j] = random_rotation(rng, max_angle);
    c.root_positions[f] = Vec3(pos(rng), 90.0f + 0.1f * pos(rng), pos(rng));
  }
  return c;
}

}  // namespace mofa::test

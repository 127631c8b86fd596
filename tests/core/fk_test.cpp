#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "clip/clip.h"
#include "math/rotation.h"
#include "skeleton/skeleton.h"

namespace mofa {
namespace {

constexpr float kHalfPi = 1.57079632679f;

Skeleton make_skeleton(const std::vector<int>& parents, const std::vector<Vec3>& offsets) {
  Skeleton s;
  for (size_t j = 0; j < parents.size(); ++j) s.names.push_back("j" + std::to_string(j));
  s.parents = parents;
  s.offsets = offsets;
  s.end_sites.assign(parents.size(), Vec3(0.0f));
  s.has_end_site.assign(parents.size(), 0);
  return s;
}

// root -> a -> b, each bone 10 cm along the parent's +X.
Skeleton chain() { return make_skeleton({-1, 0, 1}, {Vec3(0), Vec3(10, 0, 0), Vec3(10, 0, 0)}); }

void expect_vec_near(const Vec3& a, const Vec3& b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Skeleton, FindAndValid) {
  const Skeleton s = chain();
  EXPECT_EQ(s.find("j1"), 1);
  EXPECT_EQ(s.find("nope"), -1);
  std::string why;
  EXPECT_TRUE(s.valid(&why)) << why;
  EXPECT_TRUE(s.valid());
}

TEST(Skeleton, ValidRejectsBadParentsAndSizes) {
  std::string why;
  // Parent after the child.
  EXPECT_FALSE(make_skeleton({-1, 2, 0}, std::vector<Vec3>(3)).valid(&why));
  EXPECT_FALSE(why.empty());
  // Self parent, a second root, root not first.
  EXPECT_FALSE(make_skeleton({-1, 1}, std::vector<Vec3>(2)).valid());
  EXPECT_FALSE(make_skeleton({-1, -1}, std::vector<Vec3>(2)).valid());
  EXPECT_FALSE(make_skeleton({0, -1}, std::vector<Vec3>(2)).valid());
  // parents[j] < j but not depth-first: joint 3 returns into joint 1's
  // subtree after joint 2 closed it.
  EXPECT_FALSE(make_skeleton({-1, 0, 0, 1}, std::vector<Vec3>(4)).valid(&why));
  // Depth-first with branching back to an ancestor is fine.
  EXPECT_TRUE(make_skeleton({-1, 0, 1, 1, 0, 4}, std::vector<Vec3>(6)).valid(&why)) << why;
  // Size mismatches, each array in turn.
  Skeleton s = chain();
  s.offsets.pop_back();
  EXPECT_FALSE(s.valid(&why));
  s = chain();
  s.names.pop_back();
  EXPECT_FALSE(s.valid());
  s = chain();
  s.has_end_site.push_back(1);
  EXPECT_FALSE(s.valid());
  s = chain();
  s.end_sites.clear();
  EXPECT_FALSE(s.valid());
  EXPECT_FALSE(Skeleton{}.valid());
}

TEST(ForwardKinematics, RestPose) {
  const Skeleton s = chain();
  const Quat id(1, 0, 0, 0);
  const Quat local[3] = {id, id, id};
  Vec3 pos[3];
  Quat rot[3];
  forward_kinematics(s, local, Vec3(1, 2, 3), pos, rot);
  expect_vec_near(pos[0], Vec3(1, 2, 3));
  expect_vec_near(pos[1], Vec3(11, 2, 3));
  expect_vec_near(pos[2], Vec3(21, 2, 3));
  for (const Quat& q : rot) EXPECT_TRUE(same_rotation(q, id));
}

TEST(ForwardKinematics, ChainWithRightAngles) {
  const Skeleton s = chain();
  const Quat rz = quat_from_axis_angle(Vec3(0, 0, 1), kHalfPi);  // +X -> +Y
  const Quat ry = quat_from_axis_angle(Vec3(0, 1, 0), kHalfPi);  // +Z -> +X, +X -> -Z
  const Quat id(1, 0, 0, 0);
  // Root turned 90 deg about Z, joint a turned 90 deg about Y, b unrotated.
  const Quat local[3] = {rz, ry, id};
  Vec3 pos[3];
  Quat rot[3];
  forward_kinematics(s, local, Vec3(5, 0, 0), pos, rot);
  // pos0 = root translation (5, 0, 0).
  // pos1 = pos0 + Rz * (10, 0, 0) = (5, 0, 0) + (0, 10, 0) = (5, 10, 0).
  // pos2 = pos1 + (Rz Ry) * (10, 0, 0): Ry takes +X to -Z, Rz leaves -Z alone,
  //      = (5, 10, 0) + (0, 0, -10) = (5, 10, -10).
  expect_vec_near(pos[0], Vec3(5, 0, 0));
  expect_vec_near(pos[1], Vec3(5, 10, 0));
  expect_vec_near(pos[2], Vec3(5, 10, -10));
  EXPECT_TRUE(same_rotation(rot[0], rz));
  EXPECT_TRUE(same_rotation(rot[1], rz * ry));
  EXPECT_TRUE(same_rotation(rot[2], rz * ry));
  // Global rotation of b maps its local +X (the next bone) to world -Z and
  // local +Z to: Ry(+Z) = +X, then Rz(+X) = +Y.
  expect_vec_near(rot[2] * Vec3(1, 0, 0), Vec3(0, 0, -1));
  expect_vec_near(rot[2] * Vec3(0, 0, 1), Vec3(0, 1, 0));
}

TEST(ForwardKinematics, BranchesAndNullOutputs) {
  // root -> spine (0, 20, 0) -> head (0, 10, 0); root -> leg (0, -30, 0).
  const Skeleton s =
      make_skeleton({-1, 0, 1, 0}, {Vec3(0), Vec3(0, 20, 0), Vec3(0, 10, 0), Vec3(0, -30, 0)});
  ASSERT_TRUE(s.valid());
  const Quat id(1, 0, 0, 0);
  const Quat rx = quat_from_axis_angle(Vec3(1, 0, 0), kHalfPi);  // +Y -> +Z
  const Quat local[4] = {id, rx, id, id};
  Vec3 pos[4];
  forward_kinematics(s, local, Vec3(0, 100, 0), pos, nullptr);
  // spine at (0, 120, 0); head = spine + Rx (0, 10, 0) = (0, 120, 10);
  // the leg hangs from the unrotated root: (0, 70, 0).
  expect_vec_near(pos[1], Vec3(0, 120, 0));
  expect_vec_near(pos[2], Vec3(0, 120, 10));
  expect_vec_near(pos[3], Vec3(0, 70, 0));
  Quat rot[4];
  forward_kinematics(s, local, Vec3(0), nullptr, rot);
  EXPECT_TRUE(same_rotation(rot[2], rx));
  EXPECT_TRUE(same_rotation(rot[3], id));
}

Clip two_frame_clip() {
  Clip c;
  c.skeleton = chain();
  c.num_frames = 2;
  const Quat id(1, 0, 0, 0);
  const Quat rz = quat_from_axis_angle(Vec3(0, 0, 1), kHalfPi);
  c.rotations = {id, id, id, rz, id, id};
  c.root_positions = {Vec3(0), Vec3(0, 0, 7)};
  return c;
}

TEST(Clip, JointPositions) {
  const Clip c = two_frame_clip();
  std::string why;
  ASSERT_TRUE(c.valid(&why)) << why;
  const std::vector<Vec3> p = clip_joint_positions(c);
  ASSERT_EQ(p.size(), 6u);
  expect_vec_near(p[2], Vec3(20, 0, 0));
  // Frame 1: root at (0, 0, 7) turned +X -> +Y: joints at y = 10, 20.
  expect_vec_near(p[3], Vec3(0, 0, 7));
  expect_vec_near(p[4], Vec3(0, 10, 7));
  expect_vec_near(p[5], Vec3(0, 20, 7));
}

TEST(Clip, ValidRejects) {
  std::string why;
  Clip c = two_frame_clip();
  c.rotations.pop_back();
  EXPECT_FALSE(c.valid(&why));
  c = two_frame_clip();
  c.root_positions.push_back(Vec3(0));
  EXPECT_FALSE(c.valid());
  c = two_frame_clip();
  c.fps = 0;
  EXPECT_FALSE(c.valid());
  c = two_frame_clip();
  c.root_positions[1].y = NAN;
  EXPECT_FALSE(c.valid());
  c = two_frame_clip();
  c.rotations[4].x = INFINITY;
  EXPECT_FALSE(c.valid());
  c = two_frame_clip();
  c.rotations[4] = Quat(0, 0, 0, 0);  // what std::vector<Quat>(n) holds
  EXPECT_FALSE(c.valid());
  c = two_frame_clip();
  c.skeleton.offsets[1].z = NAN;
  EXPECT_FALSE(c.valid());
  c = two_frame_clip();
  c.skeleton.parents[1] = 2;
  EXPECT_FALSE(c.valid());
  // An empty clip on a valid skeleton is fine.
  c = two_frame_clip();
  c.num_frames = 0;
  c.rotations.clear();
  c.root_positions.clear();
  EXPECT_TRUE(c.valid(&why)) << why;
  EXPECT_TRUE(clip_joint_positions(c).empty());
}

}  // namespace
}  // namespace mofa

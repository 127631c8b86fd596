#include "clip/heading.h"

#include <gtest/gtest.h>

#include "clip_fixtures.h"

using namespace mofa;

namespace {
constexpr float kPi = 3.14159265f;

// The Bandai-like rig standing upright facing +Z: its Hips' local +X (the
// spine) points up, local -Y (its left) along world +X.
Quat bandai_upright() {
  Mat3 m;
  m[0] = Vec3(0, 1, 0);   // local x -> up
  m[1] = Vec3(-1, 0, 0);  // local y -> world -X (its right)
  m[2] = Vec3(0, 0, 1);   // local z -> forward
  return quat_from_mat3(m);
}
}  // namespace

TEST(HeadingAxis, UsesTheHipsOfEitherRig) {
  const HeadingAxis a = heading_axis(test::world_aligned_skeleton());
  EXPECT_EQ(a.anchor, 0);
  EXPECT_NEAR(a.left.x, 1.0f, 1e-6f);
  EXPECT_NEAR(a.left.y, 0.0f, 1e-6f);
  const HeadingAxis b = heading_axis(test::bandai_like_skeleton());
  EXPECT_EQ(b.anchor, 0);
  EXPECT_NEAR(b.left.y, -1.0f, 1e-5f);
}

TEST(HeadingAxis, AnchorsBelowAStaticRoot) {
  // Bandai-Namco's joint_Root kept (it moves in a few clips): the pair hangs
  // off Hips, so Hips' rotation gives the heading.
  const Skeleton inner = test::bandai_like_skeleton();
  Skeleton s;
  test::add_joint(&s, "joint_Root", "", Vec3(0));
  for (int j = 0; j < inner.num_joints(); ++j) {
    test::add_joint(&s, inner.names[j], j == 0 ? "joint_Root" : inner.names[inner.parents[j]],
                    inner.offsets[j], inner.has_end_site[j], inner.end_sites[j]);
  }
  const HeadingAxis a = heading_axis(s);
  EXPECT_EQ(s.names[a.anchor], "Hips");
  std::vector<Quat> pose(s.num_joints(), Quat(1, 0, 0, 0));
  pose[1] = quat_from_yaw(0.5f) * bandai_upright();
  EXPECT_NEAR(heading_of(s, a, pose.data()), 0.5f, 1e-5f);
  pose[0] = quat_from_yaw(-0.2f);  // turning the root turns everything below
  EXPECT_NEAR(heading_of(s, a, pose.data()), 0.3f, 1e-5f);
}

TEST(HeadingAxis, SkipsCoincidentHipJoints) {
  // CMU: LHipJoint/RHipJoint sit on the root; the legs below them do not.
  Skeleton s;
  test::add_joint(&s, "Hips", "", Vec3(0));
  test::add_joint(&s, "LHipJoint", "Hips", Vec3(0));
  test::add_joint(&s, "LeftUpLeg", "LHipJoint", Vec3(0, 0, -3), true, Vec3(0, -40, 0));
  test::add_joint(&s, "RHipJoint", "Hips", Vec3(0));
  test::add_joint(&s, "RightUpLeg", "RHipJoint", Vec3(0, 0, 3), true, Vec3(0, -40, 0));
  const HeadingAxis a = heading_axis(s);
  EXPECT_EQ(a.anchor, 0);
  EXPECT_NEAR(a.left.z, -1.0f, 1e-6f);
}

TEST(Heading, IsTheYawOfTheRootFromPlusZ) {
  const Skeleton s = test::world_aligned_skeleton();
  const HeadingAxis axis = heading_axis(s);
  std::vector<Quat> pose(s.num_joints(), Quat(1, 0, 0, 0));
  EXPECT_NEAR(heading_of(s, axis, pose.data()), 0.0f, 1e-6f);
  for (float yaw : {0.3f, -1.2f, 2.9f, -3.0f}) {
    pose[0] = quat_from_yaw(yaw);
    EXPECT_NEAR(heading_of(s, axis, pose.data()), yaw, 1e-5f);
    // Leaning forward (pitch about the left axis) does not turn the heading.
    pose[0] = quat_from_yaw(yaw) * quat_from_axis_angle(Vec3(1, 0, 0), 0.8f);
    EXPECT_NEAR(heading_of(s, axis, pose.data()), yaw, 1e-5f);
  }
}

TEST(Heading, WorksWithFramesNotAlignedWithTheWorld) {
  const Skeleton s = test::bandai_like_skeleton();
  const HeadingAxis axis = heading_axis(s);
  std::vector<Quat> pose(s.num_joints(), Quat(1, 0, 0, 0));
  pose[0] = bandai_upright();
  EXPECT_NEAR(heading_of(s, axis, pose.data()), 0.0f, 1e-5f);
  pose[0] = quat_from_yaw(1.0f) * bandai_upright();
  EXPECT_NEAR(heading_of(s, axis, pose.data()), 1.0f, 1e-5f);
}

TEST(Heading, ClipHeadingsFollowTheRoot) {
  Clip c = test::still_clip(test::world_aligned_skeleton(), 3);
  c.frame_rotations(1)[0] = quat_from_yaw(kPi / 2);
  c.frame_rotations(2)[0] = quat_from_yaw(-kPi + 0.01f);
  const std::vector<float> h = clip_headings(c);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_NEAR(h[0], 0.0f, 1e-6f);
  EXPECT_NEAR(h[1], kPi / 2, 1e-5f);
  EXPECT_NEAR(h[2], -kPi + 0.01f, 1e-5f);
}

TEST(WrapAngle, IsHalfOpen) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-5f);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-5f);
  EXPECT_GT(wrap_angle(-kPi), 0.0f);
  EXPECT_NEAR(wrap_angle(0.25f), 0.25f, 1e-7f);
}

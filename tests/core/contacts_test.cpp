#include "clip/contacts.h"

#include <gtest/gtest.h>

#include "clip_fixtures.h"

using namespace mofa;

namespace {

constexpr float kSwing = -0.61f;  // 35 degrees forward: the ankle rises ~15 cm

// 60 frames at 30 fps, root still unless sliding:
//   left foot swings (lifted) on frames 10..19, right on 30..39;
//   frames 45..54 the whole body slides +x at 100 cm/s, feet flat on the floor.
Clip stepping_clip() {
  Clip c = test::still_clip(test::world_aligned_skeleton(), 60);
  const Skeleton& sk = c.skeleton;
  const Quat swing = quat_from_axis_angle(Vec3(1, 0, 0), kSwing);
  for (int f = 0; f < 60; ++f) {
    if (f >= 10 && f <= 19) c.frame_rotations(f)[sk.find("LeftUpLeg")] = swing;
    if (f >= 30 && f <= 39) c.frame_rotations(f)[sk.find("RightUpLeg")] = swing;
    const float slide = static_cast<float>(std::clamp(f, 44, 54) - 44) * 100.0f / 30.0f;
    c.root_positions[f].x += slide;
  }
  return c;
}

}  // namespace

TEST(FootContacts, FindsTheStepsOfAKnownClip) {
  const Clip c = stepping_clip();
  FootContacts fc;
  std::string error;
  ASSERT_TRUE(foot_contacts(c, ContactParams{}, &fc, &error)) << error;
  ASSERT_EQ(fc.num_frames, 60);
  const Skeleton& sk = c.skeleton;
  EXPECT_EQ(fc.left_joints, (std::vector<int>{sk.find("LeftFoot"), sk.find("LeftToeBase")}));
  EXPECT_EQ(fc.right_joints, (std::vector<int>{sk.find("RightFoot"), sk.find("RightToeBase")}));
  for (int f = 0; f < 60; ++f) {
    // Sliding frames: on the floor but moving. Frame 54 is where the slide
    // ends, so the feet stand there (forward difference 0).
    const bool sliding = f >= 45 && f <= 53;
    const bool left_up = f >= 10 && f <= 19;
    const bool right_up = f >= 30 && f <= 39;
    EXPECT_EQ(fc.left[f], !(left_up || sliding)) << "frame " << f;
    EXPECT_EQ(fc.right[f], !(right_up || sliding)) << "frame " << f;
    EXPECT_EQ(fc.joint_contact[f * sk.num_joints() + sk.find("LeftToeBase")], fc.left[f]) << f;
    EXPECT_EQ(fc.joint_contact[f * sk.num_joints() + sk.find("Hips")], 0);
  }
}

TEST(FootContacts, ThresholdsAreParameters) {
  const Clip c = stepping_clip();
  FootContacts fc;
  ContactParams loose;
  loose.speed_cm_s = 150.0f;  // the slide is 100 cm/s
  loose.height_cm = 20.0f;    // the swing lifts the ankle ~15 cm
  ASSERT_TRUE(foot_contacts(c, loose, &fc, nullptr));
  for (int f = 0; f < 60; ++f) EXPECT_TRUE(fc.left[f] && fc.right[f]) << f;
}

TEST(FootContacts, AFootLiftedAllClipLongIsNeverDown) {
  // Standing on the right leg: the left ankle's floor is the right ankle's.
  Clip c = test::still_clip(test::world_aligned_skeleton(), 10);
  for (int f = 0; f < 10; ++f) {
    c.frame_rotations(f)[c.skeleton.find("LeftUpLeg")] = quat_from_axis_angle(Vec3(1, 0, 0), kSwing);
  }
  FootContacts fc;
  ASSERT_TRUE(foot_contacts(c, ContactParams{}, &fc, nullptr));
  for (int f = 0; f < 10; ++f) {
    EXPECT_FALSE(fc.left[f]);
    EXPECT_TRUE(fc.right[f]);
  }
}

TEST(FootContacts, NeedsFeet) {
  Skeleton sk;
  test::add_joint(&sk, "Hips", "", Vec3(0));
  test::add_joint(&sk, "LeftArm", "Hips", Vec3(10, 0, 0));
  test::add_joint(&sk, "RightArm", "Hips", Vec3(-10, 0, 0));
  FootContacts fc;
  std::string error;
  EXPECT_FALSE(foot_contacts(test::still_clip(sk, 3), ContactParams{}, &fc, &error));
  EXPECT_NE(error.find("foot"), std::string::npos);
}

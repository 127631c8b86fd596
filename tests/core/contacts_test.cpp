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

TEST(FootContacts, FromProbabilitiesWithHysteresisAndMinimumLength) {
  const Clip c = test::still_clip(test::world_aligned_skeleton(), 20);
  std::vector<int> left, right;
  ASSERT_TRUE(find_foot_joints(c.skeleton, &left, &right, nullptr));
  const int F = static_cast<int>(left.size() + right.size());
  ASSERT_EQ(F, 4);
  // Channel 0 (LeftFoot): on at 0.7, wavers to 0.5 (kept: above `off`), a
  // one-frame dip to 0.1 at frame 6 (filled: shorter than min_frames), off
  // from frame 12. Channel 2 (RightFoot): a 2-frame blip at 0.9 (dropped),
  // then 0.55 (never above `on`: never enters). Others 0.
  std::vector<float> prob(20 * F, 0.0f);
  for (int f = 0; f < 20; ++f) {
    float p = f < 12 ? (f % 2 ? 0.5f : 0.7f) : 0.2f;
    if (f == 6) p = 0.1f;
    prob[f * F + 0] = p;
    prob[f * F + 2] = (f == 3 || f == 4) ? 0.9f : f > 10 ? 0.55f : 0.0f;
  }
  FootContacts fc;
  std::string error;
  ASSERT_TRUE(contacts_from_probabilities(c, prob, ContactHysteresis{}, &fc, &error)) << error;
  const int J = c.num_joints();
  for (int f = 0; f < 20; ++f) {
    EXPECT_EQ(fc.joint_contact[f * J + left[0]], f < 12 ? 1 : 0) << f;
    EXPECT_EQ(fc.left[f], f < 12 ? 1 : 0) << f;
    EXPECT_EQ(fc.right[f], 0) << f;
    EXPECT_EQ(fc.joint_contact[f * J + right[0]], 0) << f;
  }
  prob.pop_back();
  EXPECT_FALSE(contacts_from_probabilities(c, prob, ContactHysteresis{}, &fc, &error));
  EXPECT_NE(error.find("79 values for 20 frames of 4 foot joints"), std::string::npos) << error;
}

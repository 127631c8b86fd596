#include "clip/representation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clip/clip_ops.h"
#include "clip_fixtures.h"

using namespace mofa;

namespace {

constexpr float kPi = 3.14159265f;

float max_position_error(const Clip& a, const Clip& b) {
  const std::vector<Vec3> pa = clip_joint_positions(a), pb = clip_joint_positions(b);
  float worst = 0.0f;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, glm::length(pa[i] - pb[i]));
  return worst;
}

// The whole clip turned by `yaw` about the vertical through the origin, then moved.
Clip turned_and_moved(const Clip& c, float yaw, const Vec3& shift) {
  Clip out = c;
  const Quat q = quat_from_yaw(yaw);
  for (int f = 0; f < c.num_frames; ++f) {
    out.frame_rotations(f)[0] = glm::normalize(q * c.frame_rotations(f)[0]);
    out.root_positions[f] = q * c.root_positions[f] + shift;
  }
  return out;
}

}  // namespace

TEST(Representation, Sizes) {
  EXPECT_EQ(local_feature_size(21), 126);
  EXPECT_EQ(motion_feature_size(21), 132);
  EXPECT_EQ(trajectory_offset(21), 126);
  const Clip c = test::random_clip(test::bandai_like_skeleton(), 5, 1);
  EXPECT_EQ(motion_features(c).size(), 5u * 132u);
  EXPECT_EQ(trajectory_features(c).size(), 5u * 6u);
  EXPECT_TRUE(motion_features(test::still_clip(test::bandai_like_skeleton(), 0)).empty());
}

TEST(Representation, RoundTripsRandomPoses) {
  for (const Skeleton& sk : {test::world_aligned_skeleton(), test::bandai_like_skeleton()}) {
    Clip c = test::random_clip(sk, 40, 2);
    for (Vec3& p : c.root_positions) p *= 0.5f;  // within +-150 cm, as canonical clips are
    const std::vector<float> x = motion_features(c);
    Clip back;
    ASSERT_TRUE(clip_from_features(sk, c.fps, x.data(), c.num_frames, &back));
    ASSERT_TRUE(back.valid());
    EXPECT_EQ(back.num_frames, c.num_frames);
    EXPECT_LT(max_position_error(c, back), 1e-4f);
    for (int f = 0; f < c.num_frames; ++f) {
      for (int j = 0; j < sk.num_joints(); ++j) {
        EXPECT_TRUE(same_rotation(c.frame_rotations(f)[j], back.frame_rotations(f)[j], 1e-5f));
      }
    }
    // Encoding the decoded clip again gives the same numbers.
    const std::vector<float> y = motion_features(back);
    for (size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(x[i], y[i], 2e-5f) << i;
  }
}

TEST(Representation, LocalMotionIgnoresTurnsAndMoves) {
  for (const Skeleton& sk : {test::world_aligned_skeleton(), test::bandai_like_skeleton()}) {
    const Clip c = test::random_clip(sk, 15, 3, 0.7f);
    const Clip d = turned_and_moved(c, 2.4f, Vec3(130, 0, -70));
    const std::vector<float> a = motion_features(c), b = motion_features(d);
    const int width = motion_feature_size(sk.num_joints());
    const int local = local_feature_size(sk.num_joints());
    for (int f = 0; f < c.num_frames; ++f) {
      for (int k = 0; k < local; ++k) ASSERT_NEAR(a[f * width + k], b[f * width + k], 2e-6f) << f << " " << k;
      // t turns with the clip: heading + 2.4, same rate.
      const float* ta = &a[f * width + local];
      const float* tb = &b[f * width + local];
      const float ha = std::atan2(ta[kTrajHeadingSin], ta[kTrajHeadingCos]);
      const float hb = std::atan2(tb[kTrajHeadingSin], tb[kTrajHeadingCos]);
      EXPECT_NEAR(wrap_angle(hb - ha - 2.4f), 0.0f, 1e-5f);
      EXPECT_NEAR(ta[kTrajHeadingRate], tb[kTrajHeadingRate], 2e-3f);
      EXPECT_NEAR(ta[kTrajRootY], tb[kTrajRootY], 1e-5f);
    }
  }
}

TEST(Representation, HeadingRateIsWrappedAndInRadiansPerSecond) {
  // A steady turn of 1 rad/s through +-pi.
  Clip c = test::still_clip(test::world_aligned_skeleton(), 60);
  for (int f = 0; f < c.num_frames; ++f) c.frame_rotations(f)[0] = quat_from_yaw(2.5f + f / 30.0f);
  const std::vector<float> t = trajectory_features(c);
  for (int f = 0; f < c.num_frames; ++f)
    EXPECT_NEAR(t[f * kTrajectorySize + kTrajHeadingRate], 1.0f, 1e-3f) << f;
  EXPECT_EQ(heading_rates({0.5f}, 30.0f), std::vector<float>{0.0f});
  EXPECT_NEAR(heading_rates({kPi - 0.05f, -kPi + 0.05f}, 10.0f)[0], 1.0f, 1e-4f);
}

TEST(Representation, GroundPathFromClipAndFeaturesAgree) {
  Clip c = test::random_clip(test::bandai_like_skeleton(), 9, 4, 0.8f);
  canonicalize(&c);
  const std::vector<float> x = motion_features(c);
  const std::vector<GroundPoint> a = ground_path(c), b = ground_path(x.data(), c.num_frames, c.num_joints());
  ASSERT_EQ(a.size(), 9u);
  ASSERT_EQ(b.size(), 9u);
  EXPECT_NEAR(a[0].x, 0.0f, 1e-6f);
  EXPECT_NEAR(a[0].heading, 0.0f, 1e-5f);
  for (size_t f = 0; f < a.size(); ++f) {
    EXPECT_EQ(a[f].x, c.root_positions[f].x);
    EXPECT_EQ(a[f].z, c.root_positions[f].z);
    EXPECT_NEAR(a[f].x, b[f].x, 1e-6f);
    EXPECT_NEAR(wrap_angle(a[f].heading - b[f].heading), 0.0f, 1e-5f);
  }
}

TEST(Representation, DecoderRefusesGarbage) {
  const Skeleton sk = test::world_aligned_skeleton();
  const Clip c = test::random_clip(sk, 3, 5);
  std::vector<float> x = motion_features(c);
  Clip out;
  std::vector<float> bad = x;
  bad[7] = NAN;
  EXPECT_FALSE(clip_from_features(sk, 30.0f, bad.data(), 3, &out));
  bad = x;
  for (int k = 0; k < 6; ++k) bad[6 + k] = k < 3 ? 1.0f : 2.0f;  // parallel halves
  EXPECT_FALSE(clip_from_features(sk, 30.0f, bad.data(), 3, &out));
  bad = x;
  bad[trajectory_offset(sk.num_joints()) + kTrajHeadingCos] = 0.0f;
  bad[trajectory_offset(sk.num_joints()) + kTrajHeadingSin] = 0.0f;
  EXPECT_FALSE(clip_from_features(sk, 30.0f, bad.data(), 3, &out));
  EXPECT_EQ(out.num_frames, 0);
  // Unnormalised 6D and (cos, sin) decode: a model's output need not be exact.
  for (float& v : x) v *= 3.0f;
  ASSERT_TRUE(clip_from_features(sk, 30.0f, x.data(), 3, &out));
  EXPECT_TRUE(same_rotation(out.frame_rotations(1)[4], c.frame_rotations(1)[4], 1e-5f));
}

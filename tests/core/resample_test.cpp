#include <gtest/gtest.h>

#include "clip/clip_ops.h"
#include "clip_fixtures.h"

using namespace mofa;

TEST(Resample, ThirtyToTwentyKeepsTheDuration) {
  const Clip c = test::random_clip(test::world_aligned_skeleton(), 31, 1);
  const Clip r = resample(c, 20.0f);
  EXPECT_EQ(r.fps, 20.0f);
  EXPECT_EQ(r.num_frames, 21);  // 1.0 s at 30 fps -> frames at 0, 0.05, ..., 1.0 s
  EXPECT_TRUE(r.valid());
  EXPECT_FLOAT_EQ(r.duration_s(), c.duration_s());
  // BVH's rounded frame time 0.0333333 s must not cost the last frame.
  Clip rounded = c;
  rounded.fps = 1.0f / 0.0333333f;
  EXPECT_EQ(resample(rounded, 20.0f).num_frames, 21);
  // A duration that is no multiple of 1/20 s drops the part after the last output frame.
  EXPECT_EQ(resample(test::random_clip(test::world_aligned_skeleton(), 32, 2), 20.0f).num_frames, 21);
}

TEST(Resample, KeepsFramesThatFallOnSourceFrames) {
  const Clip c = test::random_clip(test::bandai_like_skeleton(), 31, 3);
  const Clip r = resample(c, 20.0f);
  // Output frame 2i is at source frame 3i.
  for (int i = 0; 2 * i < r.num_frames; ++i) {
    EXPECT_EQ(r.root_positions[2 * i], c.root_positions[3 * i]);
    for (int j = 0; j < c.num_joints(); ++j) {
      EXPECT_TRUE(same_rotation(r.frame_rotations(2 * i)[j], c.frame_rotations(3 * i)[j], 1e-6f));
    }
  }
}

TEST(Resample, InterpolatesBetweenSourceFrames) {
  const Clip c = test::random_clip(test::world_aligned_skeleton(), 4, 4, 1.0f);
  const Clip r = resample(c, 20.0f);
  ASSERT_EQ(r.num_frames, 3);
  // Output frame 1 is 1.5 source frames in: halfway between 1 and 2.
  const Vec3 mid = (c.root_positions[1] + c.root_positions[2]) * 0.5f;
  EXPECT_NEAR(glm::length(r.root_positions[1] - mid), 0.0f, 1e-4f);
  for (int j = 0; j < c.num_joints(); ++j) {
    const Quat a = c.frame_rotations(1)[j], b = c.frame_rotations(2)[j], m = r.frame_rotations(1)[j];
    EXPECT_NEAR(rotation_distance(a, m), rotation_distance(m, b), 1e-4f);
    EXPECT_NEAR(rotation_distance(a, m) * 2, rotation_distance(a, b), 1e-4f);
  }
}

TEST(Resample, SameRateIsACopyAndUpsamplingWorks) {
  const Clip c = test::random_clip(test::world_aligned_skeleton(), 10, 5);
  const Clip same = resample(c, 30.0f);
  EXPECT_EQ(same.num_frames, 10);
  EXPECT_EQ(same.root_positions, c.root_positions);
  const Clip up = resample(c, 60.0f);
  EXPECT_EQ(up.num_frames, 19);
  EXPECT_EQ(up.root_positions[18], c.root_positions[9]);
}

TEST(Resample, EdgeCases) {
  EXPECT_EQ(resample(test::still_clip(test::world_aligned_skeleton(), 0), 20.0f).num_frames, 0);
  const Clip one = resample(test::still_clip(test::world_aligned_skeleton(), 1), 20.0f);
  EXPECT_EQ(one.num_frames, 1);
  EXPECT_TRUE(one.valid());
}

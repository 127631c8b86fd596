#include <gtest/gtest.h>

#include <algorithm>

#include "clip/clip_ops.h"
#include "clip/heading.h"
#include "clip_fixtures.h"

using namespace mofa;

namespace {

void expect_canonical(const Clip& c) {
  EXPECT_NEAR(clip_headings(c)[0], 0.0f, 1e-5f);
  EXPECT_EQ(c.root_positions[0].x, 0.0f);
  EXPECT_EQ(c.root_positions[0].z, 0.0f);
  const std::vector<Vec3> p = clip_joint_positions(c);
  float lowest = p[0].y;
  for (int j = 0; j < c.num_joints(); ++j) lowest = std::min(lowest, p[j].y);
  EXPECT_NEAR(lowest, 0.0f, 1e-4f);
}

}  // namespace

TEST(Canonicalize, PutsFrameZeroAtTheOriginFacingPlusZ) {
  for (const Skeleton& sk : {test::world_aligned_skeleton(), test::bandai_like_skeleton()}) {
    Clip c = test::random_clip(sk, 20, 7, 0.6f);
    const Clip before = c;
    canonicalize(&c);
    expect_canonical(c);
    // One rigid motion of the whole clip: distances between any two joints,
    // across frames too, are kept, and no local rotation below the root moves.
    const std::vector<Vec3> a = clip_joint_positions(before), b = clip_joint_positions(c);
    for (size_t i = 0; i < a.size(); i += 7) {
      for (size_t k = 0; k < a.size(); k += 11) {
        EXPECT_NEAR(glm::length(a[i] - a[k]), glm::length(b[i] - b[k]), 2e-3f);
      }
      EXPECT_NEAR(a[i].y - b[i].y, a[0].y - b[0].y, 1e-3f);  // heights shift by one constant
    }
    for (int f = 0; f < c.num_frames; ++f) {
      for (int j = 1; j < c.num_joints(); ++j)
        EXPECT_EQ(c.frame_rotations(f)[j], before.frame_rotations(f)[j]);
    }
  }
}

TEST(Canonicalize, IsIdempotent) {
  Clip c = test::random_clip(test::bandai_like_skeleton(), 10, 8);
  canonicalize(&c);
  Clip again = c;
  canonicalize(&again);
  for (int f = 0; f < c.num_frames; ++f) {
    EXPECT_NEAR(glm::length(again.root_positions[f] - c.root_positions[f]), 0.0f, 1e-3f);
    EXPECT_TRUE(same_rotation(again.frame_rotations(f)[0], c.frame_rotations(f)[0], 1e-5f));
  }
}

TEST(Canonicalize, EmptyClipIsLeftAlone) {
  Clip c = test::still_clip(test::world_aligned_skeleton(), 0);
  canonicalize(&c);
  EXPECT_EQ(c.num_frames, 0);
}

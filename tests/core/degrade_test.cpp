#include "data/degrade.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clip/representation.h"
#include "clip_fixtures.h"

using namespace mofa;

namespace {

// A straight walk: 4 s at 30 fps, 120 cm/s along +z, a small sway.
Clip walk() {
  Clip c = test::random_clip(test::bandai_like_skeleton(), 120, 21, 0.5f);
  for (int f = 0; f < c.num_frames; ++f)
    c.root_positions[f] = Vec3(3.0f * std::sin(f * 0.2f), 92.0f, 4.0f * f);
  return c;
}

}  // namespace

TEST(Degrade, ChangesTheRootOnly) {
  const Clip c = walk();
  const Clip d = degrade(c, DegradeParams{});
  ASSERT_TRUE(d.valid());
  ASSERT_EQ(d.num_frames, c.num_frames);
  EXPECT_EQ(d.skeleton.offsets, c.skeleton.offsets);
  float moved = 0.0f, turned = 0.0f;
  for (int f = 0; f < c.num_frames; ++f) {
    for (int j = 1; j < c.num_joints(); ++j) ASSERT_EQ(d.frame_rotations(f)[j], c.frame_rotations(f)[j]);
    moved = std::max(moved, glm::length(d.root_positions[f] - c.root_positions[f]));
    turned = std::max(turned, rotation_distance(d.frame_rotations(f)[0], c.frame_rotations(f)[0]));
  }
  EXPECT_GT(moved, 5.0f);
  EXPECT_GT(turned, 0.01f);
  EXPECT_LT(turned, 0.3f);
  // The root turns about the vertical only: the local motion m1 is unchanged.
  const std::vector<float> a = motion_features(c), b = motion_features(d);
  const int width = motion_feature_size(c.num_joints());
  for (int f = 0; f < c.num_frames; ++f) {
    for (int k = 0; k < local_feature_size(c.num_joints()); ++k)
      ASSERT_NEAR(a[f * width + k], b[f * width + k], 1e-5f);
  }
}

TEST(Degrade, IsDeterministicPerSeed) {
  const Clip c = walk();
  DegradeParams p;
  p.seed = 42;
  const Clip a = degrade(c, p), b = degrade(c, p);
  EXPECT_EQ(a.root_positions, b.root_positions);
  EXPECT_EQ(a.rotations, b.rotations);
  p.seed = 43;
  const Clip other = degrade(c, p);
  EXPECT_NE(other.root_positions, a.root_positions);
}

TEST(Degrade, ZeroParametersChangeNothing) {
  const Clip c = walk();
  DegradeParams p;
  p.jitter_cm = p.heading_jitter_deg = p.drift_cm_per_sqrt_s = 0.0f;
  p.scale_std = p.depth_scale_std = p.depth_error_cm = 0.0f;
  const Clip d = degrade(c, p);
  EXPECT_EQ(d.root_positions, c.root_positions);
  EXPECT_EQ(d.rotations, c.rotations);
}

TEST(Degrade, EachErrorHasItsDocumentedSize) {
  const Clip c = walk();
  // Jitter alone: per-frame differences with standard deviation ~jitter_cm.
  DegradeParams p;
  p.heading_jitter_deg = p.drift_cm_per_sqrt_s = p.scale_std = p.depth_scale_std = p.depth_error_cm = 0.0f;
  p.jitter_cm = 2.0f;
  double sum = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    p.seed = seed;
    const Clip d = degrade(c, p);
    for (int f = 0; f < c.num_frames; ++f) {
      const Vec3 e = d.root_positions[f] - c.root_positions[f];
      sum += e.x * e.x + e.y * e.y + e.z * e.z;
      n += 3;
    }
  }
  EXPECT_NEAR(std::sqrt(sum / n), 2.0, 0.1);
  // Scale alone: frame 0 stays, the 476 cm walk becomes ~N(1, 0.1) as long.
  p.jitter_cm = 0.0f;
  p.scale_std = 0.1f;
  double spread = 0.0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    p.seed = seed;
    const Clip d = degrade(c, p);
    EXPECT_EQ(d.root_positions[0], c.root_positions[0]);
    const float s = d.root_positions.back().z / c.root_positions.back().z;
    spread += (s - 1.0) * (s - 1.0);
  }
  EXPECT_NEAR(std::sqrt(spread / 40), 0.1, 0.04);
}

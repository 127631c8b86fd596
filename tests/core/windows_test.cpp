#include <gtest/gtest.h>

#include <cmath>

#include "clip/clip_ops.h"
#include "clip/representation.h"
#include "clip_fixtures.h"
#include "data/windows.h"

using namespace mofa;

TEST(Windows, AWindowIsTheCanonicalisedSubClip) {
  const Clip clip = test::random_clip(test::bandai_like_skeleton(), 50, 3, 0.5f);
  Clip sub;
  sub.skeleton = clip.skeleton;
  sub.fps = clip.fps;
  sub.num_frames = 20;
  const size_t J = clip.num_joints();
  sub.rotations.assign(clip.rotations.begin() + 10 * J, clip.rotations.begin() + 30 * J);
  sub.root_positions.assign(clip.root_positions.begin() + 10, clip.root_positions.begin() + 30);
  canonicalize(&sub);
  EXPECT_EQ(window_features(clip, 10, 20), motion_features(sub));

  const std::vector<float> f = window_features(clip, 10, 20);
  const int t = trajectory_offset(clip.num_joints());
  EXPECT_NEAR(f[t + kTrajRootX], 0.0f, 1e-4f);  // frame 0 at the origin ...
  EXPECT_NEAR(f[t + kTrajRootZ], 0.0f, 1e-4f);
  EXPECT_NEAR(f[t + kTrajHeadingCos], 1.0f, 1e-5f);  // ... facing +Z
}

TEST(Windows, StatsMatchADirectComputationAndFloorTheStd) {
  const Clip a = test::random_clip(test::bandai_like_skeleton(), 40, 1, 0.5f);
  const Clip b = test::random_clip(test::bandai_like_skeleton(), 25, 2, 0.5f);
  const FeatureStats s = window_feature_stats({&a, &b}, 20, 10);
  // a: windows at 0, 10, 20; b: at 0 (5 frames left over are not a window).
  std::vector<std::vector<float>> windows = {window_features(a, 0, 20), window_features(a, 10, 20),
                                             window_features(a, 20, 20), window_features(b, 0, 20)};
  const size_t width = motion_feature_size(a.num_joints());
  ASSERT_EQ(s.mean.size(), width);
  for (size_t c = 0; c < width; ++c) {
    double sum = 0, sq = 0, n = 0;
    for (const auto& w : windows)
      for (size_t i = c; i < w.size(); i += width) sum += w[i], sq += double(w[i]) * w[i], ++n;
    const double mean = sum / n, sd = std::sqrt(std::max(0.0, sq / n - mean * mean));
    EXPECT_NEAR(s.mean[c], mean, 1e-4 * (1 + std::fabs(mean))) << c;
    EXPECT_NEAR(s.std[c], std::max<double>(kMinFeatureStd, sd), 1e-3 * (1 + sd)) << c;
  }
  // Every window starts at the origin facing +Z, so over one-frame windows the
  // root x has no spread at all: the floor applies.
  const FeatureStats one = window_feature_stats({&a}, 1, 1);
  EXPECT_EQ(one.std[trajectory_offset(a.num_joints()) + kTrajRootX], kMinFeatureStd);
}

TEST(Windows, ShortClipsGiveOneWindowOfTheirLength) {
  const Clip a = test::random_clip(test::bandai_like_skeleton(), 7, 4, 0.5f);
  const FeatureStats s = window_feature_stats({&a}, 120, 30);
  const std::vector<float> f = window_features(a, 0, 7);
  const size_t width = f.size() / 7;
  double mean0 = 0;
  for (int r = 0; r < 7; ++r) mean0 += f[r * width] / 7.0;
  EXPECT_NEAR(s.mean[0], mean0, 1e-5);
}

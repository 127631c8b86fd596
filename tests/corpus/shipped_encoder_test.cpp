// The shipped FID encoder on two held-out clips: two overlapping windows of
// one clip are nearer in feature space than windows of a walk and a run,
// which is what FID relies on. Prints the distances.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bvh/bvh.h"
#include "clip/clip_ops.h"
#include "clip_corpus.h"
#include "clip/window.h"
#include "io/resources.h"
#include "model/motion_encoder.h"

namespace mofa {
namespace {

TEST(ShippedEncoder, OverlappingWindowsAreNearerThanOtherMotions) {
  if (!std::filesystem::exists(shipped_encoder_path()))
    GTEST_SKIP() << "SKIPPED: no shipped encoder at " << shipped_encoder_path();
  std::string error;
  auto encoder = MotionEncoder::load(shipped_encoder_path(), &error);
  ASSERT_TRUE(encoder) << error;
  std::vector<Clip> clips;
  for (const char* name : {"dataset-1_walk_angry_001", "dataset-2_run_active_009"}) {
    const std::string path = test::corpus_clip_path(name);
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "SKIPPED: corpus clip " << path << " absent";
    Clip c;
    ASSERT_TRUE(load_bvh_clip(path, &c, &error)) << error;
    clips.push_back(resample(c, kModelFps));
  }
  ASSERT_GE(clips[0].num_frames, 70);
  const int n = std::min({60, clips[0].num_frames - 10, clips[1].num_frames});
  const std::vector<Clip> windows = {window_clip(clips[0], 0, n), window_clip(clips[0], 10, n),
                                     window_clip(clips[1], 0, n)};
  std::vector<float> f;
  ASSERT_TRUE(encoder->embed(windows, &f, &error)) << error;
  const int d = encoder->config().features;
  ASSERT_EQ(f.size(), 3u * d);
  auto dist = [&](int a, int b) {
    double s = 0;
    for (int i = 0; i < d; ++i) s += (f[a * d + i] - f[b * d + i]) * (f[a * d + i] - f[b * d + i]);
    return std::sqrt(s);
  };
  for (float v : f) ASSERT_TRUE(std::isfinite(v));
  std::printf("feature distance: walk vs walk shifted 0.5 s %.3f, walk vs run %.3f\n", dist(0, 1),
              dist(0, 2));
  EXPECT_LT(dist(0, 1), dist(0, 2));
}

}  // namespace
}  // namespace mofa

// The trainer's schedules and per-sample conditions: the keyframe curriculum,
// the keyframe sampler, trajectory-mask dropout rates, OneCycleLR against
// PyTorch's formula, the EMA update, and the config's JSON round trip.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <map>
#include <set>

#include "../core/clip_fixtures.h"
#include "clip/representation.h"
#include "model/generate_conditions.h"
#include "train/conditions.h"
#include "train/curriculum.h"
#include "train/ema.h"
#include "train/one_cycle.h"
#include "train/train_config.h"

namespace mofa {
namespace {

TEST(TrainCurriculum, FourEqualStagesOverThePlan) {
  TrainConfig c;  // {15, 10, 5, 1}, spacing up to 20
  const int64_t total = 100;
  EXPECT_EQ(keyframe_spacing_min(c, 0, total), 15);
  EXPECT_EQ(keyframe_spacing_min(c, 24, total), 15);
  EXPECT_EQ(keyframe_spacing_min(c, 25, total), 10);
  EXPECT_EQ(keyframe_spacing_min(c, 49, total), 10);
  EXPECT_EQ(keyframe_spacing_min(c, 50, total), 5);
  EXPECT_EQ(keyframe_spacing_min(c, 74, total), 5);
  EXPECT_EQ(keyframe_spacing_min(c, 75, total), 1);
  EXPECT_EQ(keyframe_spacing_min(c, 99, total), 1);
  EXPECT_EQ(keyframe_spacing_min(c, 250, total), 1);  // past the plan: the last stage
  // A plan that does not divide evenly still gives each stage its share.
  EXPECT_EQ(curriculum_stage(249, 1000, 4), 0);
  EXPECT_EQ(curriculum_stage(250, 1000, 4), 1);
  EXPECT_EQ(curriculum_stage(3, 10, 4), 1);  // 3 * 4 / 10
  EXPECT_EQ(curriculum_stage(0, 0, 4), 0);
}

// Every draw: sorted, distinct, inside the window, at least one key, all on
// one grid o + k s with s in [lo, hi]; the counts cover 1..n.
TEST(TrainConditions, KeyframesRespectSpacingAndCount) {
  TrainRng rng(3);
  for (int lo : {1, 5, 10, 15}) {
    std::set<int> counts;
    for (int draw = 0; draw < 2000; ++draw) {
      const int length = 20 + draw % 101;  // 20..120
      const std::vector<int> k = sample_keyframes(length, lo, 20, rng);
      ASSERT_FALSE(k.empty());
      ASSERT_TRUE(std::is_sorted(k.begin(), k.end()));
      ASSERT_EQ(std::set<int>(k.begin(), k.end()).size(), k.size());
      ASSERT_GE(k.front(), 0);
      ASSERT_LT(k.back(), length);
      // Keys kept from o, o + s, o + 2s, ...: every difference is a multiple of s.
      bool some_spacing = false;
      for (int s = lo; s <= 20 && !some_spacing; ++s) {
        bool fits = true;
        for (size_t i = 1; i < k.size() && fits; ++i) fits = (k[i] - k[0]) % s == 0;
        some_spacing = fits;
      }
      ASSERT_TRUE(some_spacing) << "lo " << lo << " length " << length;
      // Never closer than the smallest spacing allowed.
      for (size_t i = 1; i < k.size(); ++i) ASSERT_GE(k[i] - k[i - 1], lo);
      counts.insert(static_cast<int>(k.size()));
    }
    EXPECT_TRUE(counts.count(1)) << lo;
    EXPECT_GE(*counts.rbegin(), 120 / 20) << lo;  // many keys do happen
  }
  // A window shorter than the spacing still gets one key.
  for (int i = 0; i < 100; ++i) {
    const std::vector<int> k = sample_keyframes(3, 15, 20, rng);
    ASSERT_EQ(k.size(), 1u);
    ASSERT_LT(k[0], 3);
  }
}

TEST(TrainConditions, TrajectoryMaskModesAppearAtTheConfiguredRates) {
  TrajMaskConfig c;
  c.dense = 0.1f, c.ground = 0.2f, c.facing = 0.0f, c.sparse = 0.3f, c.none = 0.4f, c.drawn = 0.0f;
  TrainRng rng(11);
  std::map<TrajMaskMode, int> n;
  const int draws = 40000;
  for (int i = 0; i < draws; ++i) ++n[sample_traj_mask_mode(c, rng)];
  // 4 standard errors of a proportion at n = 40000: <= 0.0099.
  EXPECT_NEAR(n[TrajMaskMode::kDense] / double(draws), 0.1, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kGround] / double(draws), 0.2, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kSparse] / double(draws), 0.3, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kNone] / double(draws), 0.4, 0.01);
  EXPECT_EQ(n[TrajMaskMode::kFacing], 0);
  EXPECT_EQ(n[TrajMaskMode::kDrawn], 0);
  // The defaults (0.30 / 0.15 / 0.15 / 0.25 / 0.15 and drawn 0.5, of 1.5 in all).
  TrajMaskConfig d;
  n.clear();
  for (int i = 0; i < draws; ++i) ++n[sample_traj_mask_mode(d, rng)];
  EXPECT_NEAR(n[TrajMaskMode::kDense] / double(draws), 0.30 / 1.5, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kGround] / double(draws), 0.15 / 1.5, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kFacing] / double(draws), 0.15 / 1.5, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kSparse] / double(draws), 0.25 / 1.5, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kNone] / double(draws), 0.15 / 1.5, 0.01);
  EXPECT_NEAR(n[TrajMaskMode::kDrawn] / double(draws), 0.5 / 1.5, 0.01);
  // A zero weight never appears.
  TrajMaskConfig z;
  z.dense = 1.0f, z.ground = 0.0f, z.facing = 0.0f, z.sparse = 0.0f, z.none = 0.0f, z.drawn = 0.0f;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(sample_traj_mask_mode(z, rng), TrajMaskMode::kDense);
}

TEST(TrainConditions, TrajectoryMaskContents) {
  TrajMaskConfig c;  // sparse on 2..10 frames
  TrainRng rng(5);
  const int length = 50;
  std::vector<float> m(length * kTrajectorySize);
  auto count = [&](int channel) {
    int n = 0;
    for (int f = 0; f < length; ++f) n += m[f * kTrajectorySize + channel] > 0;
    return n;
  };
  fill_traj_mask(TrajMaskMode::kDense, length, c, rng, m.data());
  for (int ch = 0; ch < kTrajectorySize; ++ch) EXPECT_EQ(count(ch), length);
  fill_traj_mask(TrajMaskMode::kGround, length, c, rng, m.data());
  EXPECT_EQ(count(kTrajRootX), length);
  EXPECT_EQ(count(kTrajRootZ), length);
  for (int ch : {kTrajRootY, kTrajHeadingCos, kTrajHeadingSin, kTrajHeadingRate}) EXPECT_EQ(count(ch), 0);
  fill_traj_mask(TrajMaskMode::kNone, length, c, rng, m.data());
  for (int ch = 0; ch < kTrajectorySize; ++ch) EXPECT_EQ(count(ch), 0);
  fill_traj_mask(TrajMaskMode::kFacing, length, c, rng, m.data());
  for (int ch : {kTrajRootX, kTrajRootZ, kTrajHeadingCos, kTrajHeadingSin, kTrajHeadingRate})
    EXPECT_EQ(count(ch), length);
  EXPECT_EQ(count(kTrajRootY), 0);
  std::set<int> sizes;
  for (int i = 0; i < 500; ++i) {
    fill_traj_mask(TrajMaskMode::kSparse, length, c, rng, m.data());
    const int n = count(kTrajRootX);
    ASSERT_EQ(count(kTrajRootZ), n);
    ASSERT_EQ(count(kTrajHeadingRate), 0);  // a lone frame has none
    for (int f = 0; f < length; ++f) {
      const float* row = &m[f * kTrajectorySize];
      ASSERT_EQ(row[kTrajHeadingCos], row[kTrajHeadingSin]);
      ASSERT_LE(row[kTrajHeadingCos], row[kTrajRootX]);
      ASSERT_LE(row[kTrajRootY], row[kTrajHeadingCos]);  // height only with the heading, as a key's root
    }
    ASSERT_GE(n, 2);
    ASSERT_LE(n, 10);
    sizes.insert(n);
  }
  EXPECT_EQ(sizes.size(), 9u);  // every count 2..10 happens
}

// Every trajectory pattern a request produces (the conditions the sampler
// gives the model) is one training draws with probability > 0: the channel
// set of each given frame, and whether the request gives it on every frame
// or on some. Mixtures (a path and keys with roots at once) are not
// enumerated.
TEST(TrainConditions, EveryRequestPatternIsTrainedOn) {
  const int T = 40;
  using Pattern = std::pair<bool, int>;  // (every frame, channel bits)
  auto bits = [](const float* row) {
    int b = 0;
    for (int c = 0; c < kTrajectorySize; ++c) b |= row[c] != 0.0f ? 1 << c : 0;
    return b;
  };
  auto patterns = [&](const std::vector<float>& mask) {
    std::set<int> sets;
    int given = 0;
    for (int f = 0; f < T; ++f) {
      const int b = bits(&mask[f * kTrajectorySize]);
      if (b != 0) sets.insert(b), ++given;
    }
    std::set<Pattern> out;
    for (int b : sets) out.insert({given == T && sets.size() == 1, b});
    return out;
  };
  std::set<Pattern> trained;
  TrajMaskConfig c;
  TrainRng rng(3);
  std::vector<float> m(T * kTrajectorySize);
  for (int i = 0; i < 3000; ++i) {
    fill_traj_mask(sample_traj_mask_mode(c, rng), T, c, rng, m.data());
    for (const Pattern& p : patterns(m)) trained.insert(p);
  }

  const Skeleton s = test::world_aligned_skeleton();
  const int J = s.num_joints(), C = motion_feature_size(J);
  FeatureStats st;
  st.mean.assign(C, 0.0f), st.std.assign(C, 1.0f);
  auto point = [](int f, bool heading, bool height) {
    PathPoint p;
    p.frame = f, p.x = f, p.z = 2.0f * f;
    p.has_heading = heading, p.heading = 0.1f * f;
    p.has_height = height, p.y = 90.0f;
    return p;
  };
  std::map<std::string, GenerateRequest> requests;
  GenerateRequest r;
  r.frames = T;
  for (int f = 0; f < T; ++f) r.path.push_back(point(f, true, false));
  requests["the editor's spline (facing on every frame)"] = r;
  for (PathPoint& p : r.path) p.has_heading = false;
  requests["a ground path"] = r;
  for (PathPoint& p : r.path) p.has_heading = p.has_height = true;
  requests["a captured trajectory (mofa eval, --from-bvh)"] = r;
  r.path = {point(0, false, false), point(12, true, false), point(30, false, false)};
  requests["waypoints, one facing"] = r;
  r.path.clear();
  Keyframe k;
  k.local_rotations.assign(J, Quat(1, 0, 0, 0));
  k.root_position = Vec3(3, 90, 4);
  for (int f : {0, 20, 39}) k.frame = f, r.keyframes.push_back(k);
  requests["keys with roots"] = r;
  for (const auto& [name, request] : requests) {
    const GenerateConditions g = build_generate_conditions(request, s, st);
    const std::set<Pattern> want = patterns(g.traj_mask);
    ASSERT_FALSE(want.empty()) << name;
    for (const Pattern& p : want)
      EXPECT_TRUE(trained.count(p)) << name << ": channels " << p.second
                                    << (p.first ? " on every frame" : " on some") << " are never trained on";
  }
}

TEST(TrainOneCycle, MatchesPyTorchAtStartPeakAndEnd) {
  TrainConfig c;  // max 1e-4, pct 0.05, div 25, final div 1e4, momentum 0.85..0.95
  const OneCycle s(c, 1000);
  const double initial = 1e-4 / 25.0, min_lr = initial / 1e4;
  EXPECT_DOUBLE_EQ(s.lr(0), initial);
  EXPECT_DOUBLE_EQ(s.peak_step(), 49.0);  // PyTorch: pct_start * total - 1
  EXPECT_DOUBLE_EQ(s.lr(49), 1e-4);
  EXPECT_NEAR(s.lr(999), min_lr, 1e-20);
  EXPECT_NEAR(s.lr(5000), min_lr, 1e-20);  // past the plan
  // Half-way through each phase the cosine is half-way between its ends.
  EXPECT_NEAR(s.lr(524), (1e-4 + min_lr) / 2.0, 1e-16);  // (524 - 49) / (999 - 49) = 0.5
  EXPECT_LT(s.lr(10), s.lr(20));                         // rising in the warm-up
  EXPECT_GT(s.lr(600), s.lr(700));                       // falling after it
  // PyTorch's value at step 10 of 1000: anneal(initial, max, 10 / 49).
  EXPECT_NEAR(s.lr(10), initial + (1e-4 - initial) / 2.0 * (1.0 - std::cos(M_PI * 10.0 / 49.0)), 1e-18);
  // beta1 moves the other way.
  EXPECT_DOUBLE_EQ(s.momentum(0), 0.95);
  EXPECT_DOUBLE_EQ(s.momentum(49), 0.85);
  EXPECT_NEAR(s.momentum(999), 0.95, 1e-15);
  c.cycle_momentum = false;
  EXPECT_DOUBLE_EQ(OneCycle(c, 1000).momentum(500), 0.95);
  // Degenerate plans do not divide by zero.
  EXPECT_TRUE(std::isfinite(OneCycle(c, 1).lr(0)));
  EXPECT_TRUE(std::isfinite(OneCycle(c, 2).lr(1)));
}

TEST(TrainEma, UpdateFormula) {
  torch::nn::Linear model(3, 2), ema(3, 2);
  {
    torch::NoGradGuard no_grad;
    model->weight.fill_(2.0);
    model->bias.fill_(-1.0);
    ema->weight.fill_(1.0);
    ema->bias.fill_(1.0);
  }
  ema_update(*ema, *model, 0.9);
  // 0.9 * 1 + 0.1 * 2 and 0.9 * 1 + 0.1 * -1.
  EXPECT_TRUE(torch::allclose(ema->weight, torch::full({2, 3}, 1.1f)));
  EXPECT_TRUE(torch::allclose(ema->bias, torch::full({2}, 0.8f)));
  ema_update(*ema, *model, 0.0);  // decay 0 copies
  EXPECT_TRUE(torch::equal(ema->weight, model->weight));
  EXPECT_DOUBLE_EQ(ema_decay_at(0.999, false, 0), 0.999);
  EXPECT_DOUBLE_EQ(ema_decay_at(0.999, true, 0), 0.1);
  EXPECT_DOUBLE_EQ(ema_decay_at(0.999, true, 90), 0.91);
  EXPECT_DOUBLE_EQ(ema_decay_at(0.999, true, 100000), 0.999);
}

TEST(TrainConfigJson, RoundTripsAndChecksFields) {
  TrainConfig c;
  c.batch = 17;
  c.weights.foot = 0.5f;
  c.traj_mask.sparse_max = 7;
  c.curriculum_lo = {12, 3};
  c.seed = 123456789012345ull;
  TrainConfig r;
  std::string error;
  ASSERT_TRUE(train_config_from_json(train_config_to_json(c), &r, &error)) << error;
  EXPECT_EQ(train_config_to_json(r), train_config_to_json(c));
  nlohmann::json bad = train_config_to_json(c);
  bad["weights"]["traj"] = -1;
  EXPECT_FALSE(train_config_from_json(bad, &r, &error));
  EXPECT_NE(error.find("weights.traj"), std::string::npos) << error;
  bad = train_config_to_json(c);
  bad["curriculum_lo"] = {25};
  EXPECT_FALSE(train_config_from_json(bad, &r, &error));
  bad = train_config_to_json(c);
  bad["batch"] = "big";
  EXPECT_FALSE(train_config_from_json(bad, &r, &error));
  EXPECT_NE(error.find("batch"), std::string::npos);
}

}  // namespace
}  // namespace mofa

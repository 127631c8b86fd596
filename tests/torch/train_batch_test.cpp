// Training data and batches: the split and QADT pools, mirrored and
// degraded copies, normalisation, padding, what low-quality samples get
// (no trajectory anywhere, high = 0) and the sampler's random state.
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "clip/representation.h"
#include "data/split.h"
#include "retarget/body_groups.h"
#include "train/batch.h"
#include "train/train_data.h"
#include "train_fixtures.h"

namespace mofa {
namespace {

class TrainBatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    corpus_ = test::tiny_corpus(24);
    std::string error;
    TrainDataOptions o;
    o.lq_degraded = true;  // an LQ pool without marked clips
    ASSERT_TRUE(build_train_data(corpus_, o, &data_, &error)) << error;
  }
  Corpus corpus_;
  TrainData data_;
};

TEST_F(TrainBatchTest, PoolsSplitMirrorAndDegrade) {
  int train = 0, val = 0;
  for (const ClipInfo& info : corpus_.infos) (split_of(info.path) == Split::kTrain ? train : val)++;
  ASSERT_GT(val, 0) << "the fixture should put some clips in validation";
  EXPECT_EQ(data_.val.size(), static_cast<size_t>(val));
  // Every train clip and its mirror are HQ; with lq_degraded the LQ pool is
  // a degraded copy of each HQ source, and by default there is none.
  EXPECT_EQ(data_.mirrored, train);
  EXPECT_EQ(data_.hq.size(), static_cast<size_t>(2 * train));
  EXPECT_EQ(data_.lq.size(), data_.hq.size());
  for (const TrainSource& s : data_.lq) EXPECT_NE(s.degrade_seed, 0u);
  TrainData plain;
  std::string error;
  ASSERT_TRUE(build_train_data(corpus_, TrainDataOptions{}, &plain, &error)) << error;
  EXPECT_EQ(plain.hq.size(), data_.hq.size());
  EXPECT_TRUE(plain.lq.empty());
  EXPECT_EQ(plain.degraded, 0);
  for (const Clip& c : data_.clips) EXPECT_EQ(c.fps, 20.0f);
  EXPECT_EQ(data_.max_offset_diff_cm, 0.0f);  // one rig
  EXPECT_EQ(data_.stats.mean.size(), static_cast<size_t>(motion_feature_size(21)));
  for (float s : data_.stats.std) EXPECT_GE(s, kMinFeatureStd);

  // Marking clips low: they go to the LQ pool, and no degraded copies by default.
  Corpus marked = corpus_;
  for (size_t i = 0; i < marked.infos.size(); i += 2) marked.infos[i].quality = Quality::kLow;
  TrainData d;
  ASSERT_TRUE(build_train_data(marked, TrainDataOptions{}, &d, &error)) << error;
  EXPECT_GT(d.low_marked, 0);
  EXPECT_EQ(d.degraded, 0);
  EXPECT_EQ(d.lq.size(), static_cast<size_t>(2 * d.low_marked));  // with their mirrors
  for (const TrainSource& s : d.lq) EXPECT_EQ(s.degrade_seed, 0u);
  TrainDataOptions forced;
  forced.lq_degraded = true;
  forced.mirror = false;
  ASSERT_TRUE(build_train_data(marked, forced, &d, &error)) << error;
  EXPECT_EQ(d.lq.size(), static_cast<size_t>(d.low_marked) + d.hq.size());
}

// The QADT study's D_l: the same clips (mirror with original) in every mode,
// degraded, and dropped, kept high or marked low.
TEST_F(TrainBatchTest, DlShareSplitsTheHighQualityClips) {
  using M = TrainDataOptions::DlMode;
  TrainDataOptions o;
  o.dl_share = 0.5;
  TrainData drop, high, low;
  std::string error;
  o.dl_mode = M::kDrop;
  ASSERT_TRUE(build_train_data(corpus_, o, &drop, &error)) << error;
  o.dl_mode = M::kHigh;
  ASSERT_TRUE(build_train_data(corpus_, o, &high, &error)) << error;
  o.dl_mode = M::kLow;
  ASSERT_TRUE(build_train_data(corpus_, o, &low, &error)) << error;
  const size_t all = data_.hq.size();
  ASSERT_GT(drop.dl, 0);
  ASSERT_LT(static_cast<size_t>(drop.dl), all);
  EXPECT_EQ(drop.dl % 2, 0) << "a clip and its mirror go together";
  EXPECT_EQ(drop.hq.size() + drop.dl, all);
  EXPECT_TRUE(drop.lq.empty());
  EXPECT_EQ(high.hq.size(), all);
  EXPECT_EQ(low.hq.size(), drop.hq.size());
  ASSERT_EQ(low.lq.size(), static_cast<size_t>(drop.dl));
  int high_degraded = 0;
  for (const TrainSource& s : high.hq) high_degraded += s.degrade_seed != 0;
  EXPECT_EQ(high_degraded, drop.dl);
  for (const TrainSource& s : low.lq) {
    EXPECT_EQ(s.quality, Quality::kLow);
    EXPECT_NE(s.degrade_seed, 0u);
  }
}

TEST_F(TrainBatchTest, LowQualitySamplesGetNoTrajectory) {
  TrainConfig config = test::tiny_train_config();
  config.batch = 16;
  config.lq_ratio = 0.5f;
  BatchSampler sampler(data_, config, 1);
  ASSERT_EQ(sampler.lq_per_batch(), 8);
  const std::vector<SampleSpec> specs = sampler.next_specs(0, 100);
  at::Generator gen = at::detail::createCPUGenerator(1);
  const Batch b = assemble_batch(data_, specs, gen, /*contacts=*/true);
  const int64_t J6 = local_feature_size(21);
  ASSERT_EQ(b.size(), 16);
  ASSERT_EQ(b.x0.size(2), J6 + 6);
  const int64_t T = b.x0.size(1);
  ASSERT_LE(T, config.frames);
  for (int64_t i = 0; i < 16; ++i) {
    const bool hq = i < 8;
    EXPECT_EQ(b.high[i].item<float>(), hq ? 1.0f : 0.0f) << i;
    const torch::Tensor x0_traj = b.x0[i].narrow(1, J6, 6);        // (T,6)
    const torch::Tensor noise_traj = b.noise[i].narrow(1, J6, 6);  // (T,6)
    if (!hq) {
      EXPECT_EQ(x0_traj.abs().max().item<float>(), 0.0f) << i;
      EXPECT_EQ(noise_traj.abs().max().item<float>(), 0.0f) << i;
      EXPECT_EQ(b.traj[i].abs().max().item<float>(), 0.0f) << i;
      EXPECT_EQ(b.traj_mask[i].abs().max().item<float>(), 0.0f) << i;
      EXPECT_EQ(b.foot_contact[i].abs().max().item<float>(), 0.0f) << i;
    } else if (specs[i].traj_mode != TrajMaskMode::kDrawn) {
      // Given trajectory values are the target's, masked (a drawn path's
      // are the spline's: DrawnConditionsAreTheEditorsSplineOfTheCapture).
      EXPECT_TRUE(torch::equal(b.traj[i], x0_traj * b.traj_mask[i])) << i;
    }
    // The local channels and their noise are there for every sample.
    EXPECT_GT(b.noise[i].narrow(1, 0, J6).abs().max().item<float>(), 0.0f);
    // Keys are x0's m1 rows at the keyframes and nothing else.
    const torch::Tensor km = b.key_mask[i].unsqueeze(-1);  // (T,1)
    EXPECT_TRUE(torch::equal(b.keys[i], b.x0[i].narrow(1, 0, J6) * km)) << i;
    EXPECT_GE(b.key_mask[i].sum().item<float>(), 1.0f);
    // Padding: valid frames first, zero x0 and noise after them.
    const int64_t n = static_cast<int64_t>(b.valid[i].sum().item<float>());
    EXPECT_TRUE(torch::equal(b.valid[i].narrow(0, 0, n), torch::ones({n})));
    if (n < T) {
      EXPECT_EQ(b.x0[i].narrow(0, n, T - n).abs().max().item<float>(), 0.0f);
      EXPECT_EQ(b.noise[i].narrow(0, n, T - n).abs().max().item<float>(), 0.0f);
      EXPECT_EQ(b.key_mask[i].narrow(0, n, T - n).abs().max().item<float>(), 0.0f);
    }
  }
  // HQ samples carry ground-truth foot contacts (the rig has feet; the
  // smooth walk plants them at times) somewhere in the batch.
  EXPECT_GT(b.foot_contact.narrow(0, 0, 8).sum().item<float>(), 0.0f);
  // Normalised features: roughly zero-mean over real HQ frames.
  EXPECT_LT(std::fabs(b.x0.narrow(0, 0, 8).mean().item<float>()), 1.0f);
}

TEST_F(TrainBatchTest, DrawnConditionsAreTheEditorsSplineOfTheCapture) {
  TrainConfig config = test::tiny_train_config();
  config.batch = 8;
  config.lq_ratio = 0.0f;
  config.traj_mask = TrajMaskConfig{};
  config.traj_mask.dense = config.traj_mask.ground = config.traj_mask.facing = 0.0f;
  config.traj_mask.sparse = config.traj_mask.none = 0.0f;
  config.traj_mask.drawn = 1.0f;
  BatchSampler sampler(data_, config, 3);
  const std::vector<SampleSpec> specs = sampler.next_specs(0, 100);
  at::Generator gen = at::detail::createCPUGenerator(3);
  const Batch b = assemble_batch(data_, specs, gen, false);
  const int64_t J6 = local_feature_size(21);
  int differs = 0;
  for (int64_t i = 0; i < b.size(); ++i) {
    ASSERT_EQ(specs[i].traj_mode, TrajMaskMode::kDrawn);
    ASSERT_GE(specs[i].drawn_every, config.traj_mask.drawn_every_min);
    ASSERT_LE(specs[i].drawn_every, config.traj_mask.drawn_every_max);
    const int n = specs[i].length;
    // x and z on every frame, as a request's dense path gives them; no height.
    const torch::Tensor m = b.traj_mask[i].narrow(0, 0, n);  // (n,6)
    EXPECT_EQ(m.select(1, kTrajRootX).sum().item<float>(), n) << i;
    EXPECT_EQ(m.select(1, kTrajRootZ).sum().item<float>(), n) << i;
    EXPECT_EQ(m.select(1, kTrajRootY).sum().item<float>(), 0.0f) << i;
    // The first frame is a traced point: the capture's own x and z there.
    const torch::Tensor x0_traj = b.x0[i].narrow(1, J6, 6);  // (T,6)
    EXPECT_NEAR(b.traj[i][0][kTrajRootX].item<float>(), x0_traj[0][kTrajRootX].item<float>(), 1e-4) << i;
    EXPECT_NEAR(b.traj[i][0][kTrajRootZ].item<float>(), x0_traj[0][kTrajRootZ].item<float>(), 1e-4) << i;
    // Between the points the spline is smoother than the swaying capture.
    const float gap = (b.traj[i].narrow(0, 0, n).select(1, kTrajRootX) - x0_traj.narrow(0, 0, n).select(1, kTrajRootX))
                          .abs()
                          .max()
                          .item<float>();
    differs += gap > 1e-3f;
  }
  EXPECT_GT(differs, 0);
}

TEST_F(TrainBatchTest, PartialKeysHoldOneBodyGroup) {
  TrainConfig config = test::tiny_train_config();
  config.partial_keys = 1.0f;
  BatchSampler sampler(data_, config, 4);
  const std::vector<SampleSpec> specs = sampler.next_specs(0, 100);
  at::Generator gen = at::detail::createCPUGenerator(4);
  const Batch b = assemble_batch(data_, specs, gen, false);
  for (int64_t i = 0; i < b.size(); ++i) {
    for (size_t k = 0; k < specs[i].keyframes.size(); ++k) {
      const int f = specs[i].keyframes[k], g = specs[i].key_groups[k];
      ASSERT_GE(g, 0);
      const std::vector<int> joints = body_group_joints(data_.skeleton, static_cast<BodyGroup>(g));
      ASSERT_FALSE(joints.empty());
      EXPECT_EQ(b.key_joints[i][f].sum().item<float>(), static_cast<float>(joints.size())) << i << " " << f;
      for (int j : joints) EXPECT_EQ(b.key_joints[i][f][j].item<float>(), 1.0f);
    }
    // No key, no joints held.
    EXPECT_TRUE(torch::equal(b.key_joints[i].sum(1) > 0, b.key_mask[i] > 0)) << i;
  }
  config.partial_keys = 0.0f;
  BatchSampler whole(data_, config, 4);
  const Batch w = whole.next(0, 100, false);
  EXPECT_TRUE(torch::equal(w.key_joints, w.key_mask.unsqueeze(-1).expand_as(w.key_joints)));
}

TEST_F(TrainBatchTest, ShortClipsArePaddedToTheBatchLength) {
  // Clips of 40..60 frames at 30 fps are 27..40 frames at 20 fps: all
  // shorter than the 60-frame window.
  Corpus short_corpus = test::tiny_corpus(12, 40, 60);
  TrainData d;
  std::string error;
  ASSERT_TRUE(build_train_data(short_corpus, TrainDataOptions{}, &d, &error)) << error;
  TrainConfig config = test::tiny_train_config();
  BatchSampler sampler(d, config, 2);
  const Batch b = sampler.next(0, 10, false);
  const torch::Tensor lengths = b.valid.sum(1);  // (B)
  EXPECT_EQ(lengths.max().item<float>(), static_cast<float>(b.x0.size(1)));
  EXPECT_LE(b.x0.size(1), 40);
}

TEST_F(TrainBatchTest, SamplerStateRoundTrips) {
  TrainConfig config = test::tiny_train_config();
  BatchSampler a(data_, config, 9);
  a.next(0, 10, false);
  const std::string cpu = a.cpu_state();
  const torch::Tensor gen = a.generator_state().clone();
  const Batch expected = a.next(1, 10, false);
  BatchSampler b(data_, config, 12345);
  ASSERT_TRUE(b.set_state(cpu, gen));
  const Batch got = b.next(1, 10, false);
  EXPECT_TRUE(torch::equal(got.x0, expected.x0));
  EXPECT_TRUE(torch::equal(got.noise, expected.noise));
  EXPECT_TRUE(torch::equal(got.t, expected.t));
  EXPECT_TRUE(torch::equal(got.key_mask, expected.key_mask));
  EXPECT_TRUE(torch::equal(got.traj_mask, expected.traj_mask));
  EXPECT_FALSE(b.set_state("not a state", gen));
}

TEST_F(TrainBatchTest, ValidationBatchesAreFixed) {
  TrainConfig config = test::tiny_train_config();
  const std::vector<Batch> a = make_val_batches(data_, config, 20, 77, false);
  const std::vector<Batch> b = make_val_batches(data_, config, 20, 77, false);
  ASSERT_EQ(a.size(), 3u);  // 8 + 8 + 4
  EXPECT_EQ(a[2].size(), 4);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(torch::equal(a[i].x0, b[i].x0));
    EXPECT_TRUE(torch::equal(a[i].noise, b[i].noise));
    EXPECT_TRUE(torch::equal(a[i].t, b[i].t));
  }
}

}  // namespace
}  // namespace mofa

// The training losses: zero for a perfect prediction, the starred terms
// exactly zero-weighted for low-quality samples (no gradient reaches the
// trajectory-only weights from an all-LQ batch), and the FK helpers against
// the clip's own joint positions.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "clip/contacts.h"
#include "clip/representation.h"
#include "clip/window.h"
#include "train/batch.h"
#include "train/losses.h"
#include "train/trainer.h"
#include "train_fixtures.h"

namespace mofa {
namespace {

class TrainLossTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    torch::manual_seed(1);
    corpus_ = test::tiny_corpus(16);
    std::string error;
    TrainDataOptions o;
    o.lq_degraded = true;  // low-quality batches to test
    ASSERT_TRUE(build_train_data(corpus_, o, &data_, &error)) << error;
    ctx_.skeleton = data_.skeleton;
    ctx_.mean = torch::tensor(data_.stats.mean);
    ctx_.std = torch::tensor(data_.stats.std);
    ctx_.weights.foot = 1.0f;
  }
  Batch batch(float lq_ratio, uint64_t seed) {
    TrainConfig c = test::tiny_train_config();
    c.lq_ratio = lq_ratio;
    BatchSampler sampler(data_, c, seed);
    return sampler.next(0, 100, /*contacts=*/true);
  }
  // The batch's own motion as the model's prediction.
  static ModelOutput truth(const Batch& b) {
    ModelOutput out;
    out.m1 = b.x0.narrow(2, 0, local_feature_size(21)).clone();
    out.m2 = b.x0.clone();
    return out;
  }
  Corpus corpus_;
  TrainData data_;
  LossContext ctx_;
};

TEST_F(TrainLossTest, PerfectPredictionHasZeroLoss) {
  const Batch b = batch(0.25f, 3);
  ModelOutput out = truth(b);
  const LossValues v = loss_values(compute_losses(out, b, ctx_));
  EXPECT_EQ(v.rot, 0.0);
  EXPECT_EQ(v.traj, 0.0);
  EXPECT_EQ(v.vel, 0.0);
  EXPECT_EQ(v.acc, 0.0);
  EXPECT_NEAR(v.joint, 0.0, 1e-12);
  // The ground truth's own foot speed on contact frames: not zero (contacts
  // limit height and horizontal speed, and the synthetic feet bob), but finite.
  EXPECT_TRUE(std::isfinite(v.foot));
  EXPECT_GT(v.foot, 0.0);
  const LossValues noisy = loss_values(compute_losses({out.m1 + 0.1, out.m2 + 0.1, {}}, b, ctx_));
  EXPECT_NEAR(noisy.rot, 2 * 0.01, 1e-5);  // m1 and m2's local channels, each 0.1^2
  EXPECT_NEAR(noisy.traj, 0.01, 1e-5);
  EXPECT_NEAR(noisy.vel, 0.0, 1e-9);  // a constant offset has no velocity
}

TEST_F(TrainLossTest, StarredTermsIgnoreLowQualitySamples) {
  // An all-LQ batch: the starred terms are exact zeros and no gradient reaches m2.
  const Batch lq = batch(1.0f, 4);
  ASSERT_EQ(lq.high.sum().item<float>(), 0.0f);
  const int64_t J6 = local_feature_size(21);
  torch::Tensor m1 = torch::randn_like(lq.x0.narrow(2, 0, J6)).requires_grad_(true);
  torch::Tensor m2 = torch::randn_like(lq.x0).requires_grad_(true);
  const LossTerms t = compute_losses({m1, m2, {}}, lq, ctx_);
  EXPECT_EQ(t.traj.item<float>(), 0.0f);
  EXPECT_EQ(t.vel.item<float>(), 0.0f);
  EXPECT_EQ(t.acc.item<float>(), 0.0f);
  EXPECT_EQ(t.foot.item<float>(), 0.0f);
  EXPECT_GT(t.rot.item<float>(), 0.0f);
  EXPECT_GT(t.joint.item<float>(), 0.0f);
  t.total.backward();
  EXPECT_TRUE(!m2.grad().defined() || m2.grad().abs().max().item<float>() == 0.0f);
  EXPECT_GT(m1.grad().abs().max().item<float>(), 0.0f);

  // A mixed batch: the starred terms are those of its HQ samples alone, so
  // an LQ sample's (garbage) trajectory cannot move them.
  const Batch mixed = batch(0.5f, 5);
  torch::Tensor p1 = torch::randn_like(mixed.x0.narrow(2, 0, J6));
  torch::Tensor p2 = torch::randn_like(mixed.x0);
  const LossValues all = loss_values(compute_losses({p1, p2, {}}, mixed, ctx_));
  const int64_t n_hq = static_cast<int64_t>(mixed.high.sum().item<float>());
  ASSERT_GT(n_hq, 0);
  auto head = [&](const torch::Tensor& x) { return x.defined() ? x.narrow(0, 0, n_hq) : x; };
  Batch hq{head(mixed.x0),       head(mixed.noise),       head(mixed.t),         head(mixed.keys),
           head(mixed.key_mask), head(mixed.traj),        head(mixed.traj_mask), head(mixed.high),
           head(mixed.valid),    head(mixed.foot_contact), head(mixed.key_joints)};
  const LossValues only = loss_values(compute_losses({head(p1), head(p2), {}}, hq, ctx_));
  EXPECT_NEAR(all.traj, only.traj, 1e-6);
  EXPECT_NEAR(all.vel, only.vel, 1e-6);
  EXPECT_NEAR(all.acc, only.acc, 1e-6);
  EXPECT_NEAR(all.foot, only.foot, 1e-6);
  // Garbage in the LQ samples' m2 changes nothing.
  torch::Tensor p2_bad = p2.clone();
  p2_bad.narrow(0, n_hq, mixed.size() - n_hq).mul_(1000.0);
  const LossValues bad = loss_values(compute_losses({p1, p2_bad, {}}, mixed, ctx_));
  EXPECT_EQ(bad.traj, all.traj);
  EXPECT_EQ(bad.vel, all.vel);
  EXPECT_EQ(bad.acc, all.acc);
  EXPECT_EQ(bad.rot, all.rot);
}

TEST_F(TrainLossTest, AllLowQualityBatchLeavesTrajectoryWeightsWithoutGradient) {
  const ModelConfig mc = test::tiny_model_config();
  TrainConfig tc = test::tiny_train_config();
  tc.weights.foot = 1.0f;
  Trainer trainer(mc, tc, data_.skeleton, data_.stats);
  const Batch lq = batch(1.0f, 6);
  MofaModel& model = trainer.model();
  model->train();
  model->zero_grad();
  const ModelOutput out = model->forward(trainer.model_input(lq));
  compute_losses(out, lq, trainer.loss_context()).total.backward();
  int checked = 0;
  for (const auto& p : model->named_parameters()) {
    const std::string& name = p.key();
    // The trajectory encoders, TAMI and the global head see only HQ data.
    const bool trajectory_only =
        name.rfind("gte_", 0) == 0 || name.rfind("tami", 0) == 0 || name.rfind("gmg", 0) == 0;
    const torch::Tensor g = p.value().grad();
    const float size = g.defined() ? g.abs().max().item<float>() : 0.0f;
    if (trajectory_only) {
      EXPECT_EQ(size, 0.0f) << name;
      ++checked;
    } else if (name == "traj_null" || name.rfind("lmg", 0) == 0) {
      EXPECT_GT(size, 0.0f) << name;  // the learnable LQ trajectory and the local head do learn
    }
  }
  EXPECT_GE(checked, 6);
}

TEST_F(TrainLossTest, GlobalJointPositionsMatchTheClip) {
  // Features of a canonicalised window, normalised, back through the loss's
  // FK: the window's own joint positions (metres).
  const Clip& clip = data_.clips[data_.hq[0].clip];
  const int frames = std::min(40, clip.num_frames);
  const Clip w = window_clip(clip, 0, frames);
  const std::vector<float> f = motion_features(w);
  const int C = motion_feature_size(21);
  torch::Tensor x = torch::tensor(f).view({1, frames, C});  // (1,T,C)
  x = (x - ctx_.mean) / ctx_.std;                           // normalised
  const torch::Tensor p = global_joint_positions(x, ctx_);  // (1,T,J,3) m
  const std::vector<Vec3> expected = clip_joint_positions(w);
  float worst = 0.0f;
  for (int i = 0; i < frames; ++i) {
    for (int j = 0; j < 21; ++j) {
      for (int k = 0; k < 3; ++k) {
        worst = std::max(worst, std::fabs(p[0][i][j][k].item<float>() - expected[i * 21 + j][k] / 100.0f));
      }
    }
  }
  EXPECT_LT(worst, 1e-4f);  // 0.1 mm
  // Root-relative positions ignore the trajectory entirely.
  torch::Tensor moved = x.clone();
  moved.narrow(2, local_feature_size(21), 6).add_(3.0);
  EXPECT_TRUE(torch::allclose(local_joint_positions(x.narrow(2, 0, 126), ctx_),
                              local_joint_positions(moved.narrow(2, 0, 126), ctx_)));
}

TEST_F(TrainLossTest, GlobalTermsAreZeroForTheTruthAndSeeAPositionError) {
  ctx_.weights.gpos = ctx_.weights.gvel = 1.0f;
  const Batch b = batch(0.25f, 7);
  ModelOutput out = truth(b);
  const LossValues v = loss_values(compute_losses(out, b, ctx_));
  EXPECT_NEAR(v.gpos, 0.0, 1e-6);
  EXPECT_NEAR(v.gvel, 0.0, 1e-6);
  // The root 10 cm off along x on every frame (HQ samples): gpos is the
  // squared offset averaged over the 3 axes, gvel stays 0 (no velocity).
  torch::Tensor shifted = b.x0.clone();
  const int64_t x = local_feature_size(21) + kTrajRootX;
  shifted.narrow(2, x, 1).add_(10.0f / ctx_.std[x].item<float>());
  out.m2 = shifted;
  const LossValues s = loss_values(compute_losses(out, b, ctx_));
  EXPECT_NEAR(s.gpos, 100.0 / 3.0, 0.05);
  EXPECT_NEAR(s.gvel, 0.0, 1e-3);
}

TEST_F(TrainLossTest, ContactHeadIsTrainedAgainstTheCapturesContacts) {
  ctx_.weights.contact = 1.0f;
  const std::vector<int> feet = contact_channel_joints(data_.skeleton);
  ASSERT_FALSE(feet.empty());
  ctx_.feet.assign(feet.begin(), feet.end());
  const int64_t F = static_cast<int64_t>(ctx_.feet.size());
  const Batch b = batch(0.25f, 8);
  const torch::Tensor label =
      b.foot_contact.index_select(2, torch::tensor(ctx_.feet, torch::kInt64));  // (B,T,F)
  ASSERT_GT(label.sum().item<float>(), 0.0f);
  ModelOutput out = truth(b);
  out.contact = torch::zeros({b.size(), b.x0.size(1), F});  // p = 0.5 everywhere
  EXPECT_NEAR(loss_values(compute_losses(out, b, ctx_)).contact, std::log(2.0), 1e-5);
  out.contact = (label * 2 - 1) * 5.0;  // confident and right
  EXPECT_LT(loss_values(compute_losses(out, b, ctx_)).contact, 0.01);
  out.contact = (label * 2 - 1) * -5.0;  // confident and wrong
  EXPECT_GT(loss_values(compute_losses(out, b, ctx_)).contact, 4.9);

  // The model's head: (B,T,F) logits, and an all-LQ batch gives it no gradient.
  ModelConfig mc = test::tiny_model_config();
  mc.contact_joints = static_cast<int>(F);
  TrainConfig tc = test::tiny_train_config();
  tc.weights.contact = 1.0f;
  Trainer trainer(mc, tc, data_.skeleton, data_.stats);
  const Batch lq = batch(1.0f, 9);
  MofaModel& model = trainer.model();
  const ModelOutput o = model->forward(trainer.model_input(lq));
  ASSERT_TRUE(o.contact.defined());
  EXPECT_EQ(o.contact.sizes(), (std::vector<int64_t>{lq.size(), lq.x0.size(1), F}));
  model->zero_grad();
  compute_losses(o, lq, trainer.loss_context()).total.backward();
  for (const auto& p : model->named_parameters()) {
    if (p.key().rfind("contact", 0) != 0) continue;
    const torch::Tensor g = p.value().grad();
    EXPECT_TRUE(!g.defined() || g.abs().max().item<float>() == 0.0f) << p.key();
  }
}

}  // namespace
}  // namespace mofa

// The MoFA network: shapes of every variant, padding invariance, QADT's
// low-quality path, the factorisation m2 ⟂ k | (t, m1) in the code's
// structure, the FLOP count against a formula, and where gradients go.
// Small configs and one thread keep it fast; ModelBench.DISABLED_Timing
// measures the real presets (--gtest_also_run_disabled_tests).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "io/model_file_torch.h"
#include "model/model_config.h"
#include "model/mofa_model.h"

namespace mofa {
namespace {

const Variant kAllVariants[] = {Variant::kMofa,  Variant::kBase,   Variant::kFusion,
                                Variant::kNoCim, Variant::kNoLmrs, Variant::kNoTami};

// Small enough for milliseconds, every part present more than once.
ModelConfig small_config(Variant v) {
  ModelConfig c;
  c.preset = "test";
  c.variant = v;
  c.joints = 3;  // C = 24
  c.max_frames = 120;
  c.d_model = 16;
  c.heads = 2;
  c.lmrs_blocks = 2;
  c.cim_layers = 2;
  c.tami_layers = 2;
  c.ffn_mult = 2;
  c.dropout = 0.0f;
  return c;
}

class ModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    torch::manual_seed(7);
  }
};

// A random batch: every frame real, high quality, some keyframes, a sparse
// trajectory. Shapes as in mofa_model.h.
ModelInput random_input(const ModelConfig& c, int64_t B, int64_t T) {
  ModelInput in;
  in.x_t = torch::randn({B, T, c.motion_channels()});               // (B,T,C)
  in.t = torch::randint(0, 1000, {B}, torch::kInt64);               // (B)
  in.keys = torch::randn({B, T, c.local_channels()});               // (B,T,6J)
  in.key_mask = (torch::rand({B, T}) < 0.3).to(torch::kFloat);      // (B,T)
  in.key_mask.select(1, 0).fill_(1.0);                              // at least one keyframe
  in.traj = torch::randn({B, T, 6});                                // (B,T,6)
  in.traj_mask = (torch::rand({B, T, 6}) < 0.5).to(torch::kFloat);  // (B,T,6)
  in.high = torch::ones({B});                                       // (B)
  in.valid = torch::ones({B, T});                                   // (B,T)
  return in;
}

// Frames [0, n) of sample b as a batch of one.
ModelInput slice_sample(const ModelInput& in, int64_t b, int64_t n) {
  auto s = [&](const torch::Tensor& x) { return x.slice(0, b, b + 1).slice(1, 0, n).clone(); };
  ModelInput out;
  out.x_t = s(in.x_t);
  out.t = in.t.slice(0, b, b + 1).clone();
  out.keys = s(in.keys);
  out.key_mask = s(in.key_mask);
  out.traj = s(in.traj);
  out.traj_mask = s(in.traj_mask);
  out.high = in.high.slice(0, b, b + 1).clone();
  out.valid = s(in.valid);
  return out;
}

double max_abs_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

TEST_F(ModelTest, OutputShapesForEveryVariant) {
  for (Variant v : kAllVariants) {
    const ModelConfig c = small_config(v);
    MofaModel model(c);
    model->eval();
    const ModelOutput out = model->forward(random_input(c, 3, 17));
    EXPECT_EQ(out.m1.sizes(), torch::IntArrayRef({3, 17, c.local_channels()})) << variant_name(v);
    EXPECT_EQ(out.m2.sizes(), torch::IntArrayRef({3, 17, c.motion_channels()})) << variant_name(v);
    EXPECT_TRUE(torch::isfinite(out.m1).all().item<bool>());
    EXPECT_TRUE(torch::isfinite(out.m2).all().item<bool>());
    if (v == Variant::kBase) {
      EXPECT_TRUE(torch::equal(out.m1, out.m2.slice(2, 0, c.local_channels())));
    }
  }
}

TEST_F(ModelTest, UndefinedConditionsMeanNone) {
  const ModelConfig c = small_config(Variant::kMofa);
  MofaModel model(c);
  model->eval();
  ModelInput in = random_input(c, 2, 9);
  in.key_mask.zero_();
  in.traj_mask.zero_();
  const ModelOutput full = model->forward(in);
  ModelInput bare;
  bare.x_t = in.x_t;
  bare.t = in.t;
  const ModelOutput out = model->forward(bare);
  EXPECT_TRUE(torch::equal(out.m1, full.m1));
  EXPECT_TRUE(torch::equal(out.m2, full.m2));

  bare.x_t = torch::randn({1, c.max_frames + 1, c.motion_channels()});
  bare.t = torch::zeros({1}, torch::kInt64);
  EXPECT_THROW(model->forward(bare), c10::Error);
  bare.x_t = torch::randn({1, 5, c.motion_channels() - 6});
  EXPECT_THROW(model->forward(bare), c10::Error);
}

// Two samples of 13 and 41 frames (one high, one low quality) padded to 120
// with garbage, NaN included, in every input: their real frames must match a
// run of each alone at its own length, and padded frames are 0.
TEST_F(ModelTest, PaddedFramesDoNotChangeTheOutput) {
  const int64_t kT = 120;
  const int64_t lengths[] = {13, 41};
  for (Variant v : kAllVariants) {
    const ModelConfig c = small_config(v);
    MofaModel model(c);
    model->eval();
    torch::NoGradGuard no_grad;
    ModelInput in = random_input(c, 2, kT);
    in.high.index_put_({1}, 0.0);
    for (int b = 0; b < 2; ++b) {
      const int64_t n = lengths[b];
      in.valid.select(0, b).slice(0, n).zero_();
      // Garbage where padded: huge values, NaN, masks set.
      in.x_t.select(0, b).slice(0, n).normal_(0.0, 1e4);
      in.x_t.select(0, b).slice(0, n + 1, n + 2).fill_(std::numeric_limits<float>::quiet_NaN());
      in.keys.select(0, b).slice(0, n).fill_(std::numeric_limits<float>::quiet_NaN());
      in.key_mask.select(0, b).slice(0, n).fill_(1.0);
      in.traj.select(0, b).slice(0, n).normal_(0.0, 1e4);
      in.traj_mask.select(0, b).slice(0, n).fill_(1.0);
    }
    const ModelOutput batch = model->forward(in);
    for (int b = 0; b < 2; ++b) {
      const int64_t n = lengths[b];
      ModelInput alone = slice_sample(in, b, n);
      alone.valid = torch::Tensor();  // every frame real
      const ModelOutput ref = model->forward(alone);
      const torch::Tensor m1 = batch.m1.slice(0, b, b + 1);  // (1,T,6J)
      const torch::Tensor m2 = batch.m2.slice(0, b, b + 1);  // (1,T,C)
      EXPECT_LT(max_abs_diff(m1.slice(1, 0, n), ref.m1), 1e-5) << variant_name(v) << " sample " << b;
      EXPECT_LT(max_abs_diff(m2.slice(1, 0, n), ref.m2), 1e-5) << variant_name(v) << " sample " << b;
      EXPECT_EQ(m1.slice(1, n).abs().max().item<float>(), 0.0f);
      EXPECT_EQ(m2.slice(1, n).abs().max().item<float>(), 0.0f);
    }
  }
}

// QADT: a low-quality sample reads neither x_t's trajectory channels nor the
// trajectory input; in a mixed batch the high-quality neighbour still does.
TEST_F(ModelTest, LowQualityIgnoresEveryTrajectoryInput) {
  for (Variant v : kAllVariants) {
    const ModelConfig c = small_config(v);
    MofaModel model(c);
    model->eval();
    torch::NoGradGuard no_grad;
    ModelInput in = random_input(c, 2, 20);
    in.high.index_put_({0}, 0.0);
    const ModelOutput a = model->forward(in);

    ModelInput changed = in;
    changed.x_t = in.x_t.clone();
    changed.x_t.slice(2, c.local_channels()).normal_(0.0, 10.0);
    changed.traj = torch::randn_like(in.traj) * 10.0;
    changed.traj_mask = 1.0 - in.traj_mask;
    const ModelOutput b = model->forward(changed);
    EXPECT_TRUE(torch::equal(a.m1[0], b.m1[0])) << variant_name(v);
    EXPECT_TRUE(torch::equal(a.m2[0], b.m2[0])) << variant_name(v);
    EXPECT_GT(max_abs_diff(a.m1[1], b.m1[1]), 1e-4) << variant_name(v);
    EXPECT_GT(max_abs_diff(a.m2[1], b.m2[1]), 1e-4) << variant_name(v);
  }
}

// m2 ⟂ k | (t, m1), structurally: with the LMRS output held fixed, only
// kFusion's second stage reads the keyframes. Keys still matter in stage 1.
TEST_F(ModelTest, OnlyFusionFeedsKeyframesToTheSecondStage) {
  for (Variant v : kAllVariants) {
    const ModelConfig c = small_config(v);
    MofaModel model(c);
    model->eval();
    torch::NoGradGuard no_grad;
    const ModelInput in = random_input(c, 2, 20);
    ModelInput other = in;
    other.keys = torch::randn_like(in.keys);
    other.key_mask = 1.0 - in.key_mask;

    const torch::Tensor local = model->encode_local(in);  // (B,T,d)
    const ModelOutput fwd = model->forward(in);
    const ModelOutput same = model->decode(local, in);
    EXPECT_TRUE(torch::equal(fwd.m1, same.m1)) << variant_name(v);
    EXPECT_TRUE(torch::equal(fwd.m2, same.m2)) << variant_name(v);

    const ModelOutput held = model->decode(local, other);
    EXPECT_TRUE(torch::equal(held.m1, same.m1)) << variant_name(v);
    if (v == Variant::kFusion) {
      EXPECT_GT(max_abs_diff(held.m2, same.m2), 1e-4);
    } else {
      EXPECT_TRUE(torch::equal(held.m2, same.m2)) << variant_name(v);
    }
    EXPECT_GT(max_abs_diff(model->forward(other).m1, fwd.m1), 1e-4) << variant_name(v);
  }
}

// FLOPs of one forward at batch 1, written out from mofa_model.cpp's design.
double expected_flops(const ModelConfig& c, double T) {
  const double d = c.d_model, J6 = c.local_channels(), C = c.motion_channels(), f = c.ffn_mult;
  auto lin = [](double in, double out, double rows) { return 2.0 * in * out * rows; };
  const double attention = 4 * lin(d, d, T) + 2 * (2 * T * T * d);  // q, k, v, o; QK^T, AV
  const double ffn = lin(d, f * d, T) + lin(f * d, d, T);
  const double traj_mlp = lin(12, d, T) + lin(d, d, T);
  const Variant v = c.variant;

  double total = lin(C, d, T) + lin(J6 + 1, d, T) + 2 * lin(d, d, 1) + traj_mlp;  // in_proj, KPE, step, GTE
  if (v != Variant::kNoCim) total += c.cim_layers * (2 * attention + ffn);
  if (v != Variant::kNoLmrs) total += c.lmrs_blocks * (attention + ffn);
  if (v == Variant::kBase) return total + lin(d, C, T);   // GMG only
  total += lin(d, J6, T) + traj_mlp;                      // LMG, TAMI's trajectory MLP
  if (v == Variant::kFusion) total += lin(J6 + 1, d, T);  // KPE again
  if (v != Variant::kNoTami) total += c.tami_layers * (attention + ffn);
  return total + lin(d, C, T);  // GMG
}

TEST_F(ModelTest, FlopCountMatchesTheFormula) {
  for (Variant v : kAllVariants) {
    ModelConfig c = small_config(v);
    c.lmrs_blocks = 3;
    c.tami_layers = 1;
    MofaModel model(c);
    for (int frames : {1, 10, 120}) {
      EXPECT_DOUBLE_EQ(model_forward_flops(model, frames), expected_flops(c, frames))
          << variant_name(v) << " at " << frames << " frames";
    }
  }
  // Counting does not accumulate: forward passes in between (and a count
  // that throws) leave the next count as it was.
  MofaModel model(small_config(Variant::kMofa));
  const double once = model_forward_flops(model, 30);
  {
    torch::NoGradGuard no_grad;
    ModelInput in;
    in.x_t = torch::zeros({2, 30, model->config().motion_channels()});
    in.t = torch::zeros({2}, torch::kInt64);
    for (int i = 0; i < 3; ++i) model->forward(in);
  }
  EXPECT_THROW(model_forward_flops(model, model->config().max_frames + 1), c10::Error);
  EXPECT_EQ(model_forward_flops(model, 30), once);
  EXPECT_GT(once, 0.0);
}

bool has_gradient(const torch::Tensor& p) {
  return p.grad().defined() && p.grad().abs().max().item<float>() > 0;
}

// Random targets keep every gradient away from 0.
torch::Tensor loss_of(const ModelOutput& out, bool use_m2) {
  torch::Tensor loss = (out.m1 - torch::randn_like(out.m1)).pow(2).mean();
  if (use_m2) loss = loss + (out.m2 - torch::randn_like(out.m2)).pow(2).mean();
  return loss;
}

TEST_F(ModelTest, GradientsReachEveryParameter) {
  for (Variant v : kAllVariants) {
    const ModelConfig c = small_config(v);
    MofaModel model(c);
    model->train();

    // High quality only: all but the low-quality trajectory embedding.
    ModelInput in = random_input(c, 3, 16);
    loss_of(model->forward(in), true).backward();
    for (const auto& p : model->named_parameters()) {
      if (p.key() == "traj_null") {
        EXPECT_FALSE(has_gradient(p.value())) << variant_name(v);
      } else {
        EXPECT_TRUE(has_gradient(p.value())) << variant_name(v) << " " << p.key();
      }
    }

    // A mixed batch reaches the learnable trajectory embedding too.
    model->zero_grad();
    in.high.index_put_({1}, 0.0);
    loss_of(model->forward(in), true).backward();
    for (const auto& p : model->named_parameters()) {
      EXPECT_TRUE(has_gradient(p.value())) << variant_name(v) << " " << p.key();
    }
  }
}

// An all-low-quality batch supervised on m1 (QADT's local branch) teaches
// nothing about trajectories: GTE, TAMI and GMG get no gradient, nor do
// in_proj's columns for x_t's trajectory channels.
TEST_F(ModelTest, LowQualityLocalLossLeavesTrajectoryWeightsAlone) {
  for (Variant v : {Variant::kMofa, Variant::kFusion, Variant::kNoCim, Variant::kNoLmrs, Variant::kNoTami}) {
    const ModelConfig c = small_config(v);
    MofaModel model(c);
    model->train();
    ModelInput in = random_input(c, 3, 16);
    in.high.zero_();
    loss_of(model->forward(in), false).backward();
    for (const auto& p : model->named_parameters()) {
      const std::string& name = p.key();
      const bool trajectory_only =
          name.rfind("gte_", 0) == 0 || name.rfind("tami", 0) == 0 || name.rfind("gmg", 0) == 0;
      if (trajectory_only) {
        EXPECT_FALSE(has_gradient(p.value())) << variant_name(v) << " " << name;
      } else {
        EXPECT_TRUE(has_gradient(p.value())) << variant_name(v) << " " << name;
      }
    }
    const torch::Tensor w = model->named_parameters()["in_proj.weight"].grad();  // (d,C)
    EXPECT_EQ(w.slice(1, c.local_channels()).abs().max().item<float>(), 0.0f);
  }
}

TEST_F(ModelTest, TensorsRoundTripThroughTheModelFileLayer) {
  const ModelConfig c = small_config(Variant::kMofa);
  MofaModel a(c), b(c);
  a->eval();
  b->eval();
  std::vector<NamedTensor> tensors;
  tensors_from_module(*a, &tensors);
  for (const NamedTensor& t : tensors) EXPECT_EQ(t.name.find("pos"), std::string::npos) << t.name;
  std::string error;
  ASSERT_TRUE(load_module_tensors(tensors, *b, &error)) << error;
  torch::NoGradGuard no_grad;
  const ModelInput in = random_input(c, 2, 12);
  EXPECT_TRUE(torch::equal(a->forward(in).m2, b->forward(in).m2));
}

// Timings of the real presets; not part of the default run.
//   test_torch --gtest_also_run_disabled_tests --gtest_filter='ModelBench.*'
// Prints the fastest and the median of several runs: on a machine shared
// with other jobs the fastest is the model's cost, the median the machine's.
struct Timing {
  double min_ms, median_ms;
};

template <class F>
Timing time_ms(F&& f, int reps) {
  std::vector<double> ms;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms.front(), ms[ms.size() / 2]};
}

TEST(ModelBench, DISABLED_Timing) {
  for (const char* preset : {"cpu", "paper"}) {
    ModelConfig c;
    ASSERT_TRUE(model_preset(preset, &c));
    torch::manual_seed(1);
    MofaModel model(c);
    std::printf("%s: %lld parameters, %.3g FLOPs per forward at 120 frames\n", preset,
                static_cast<long long>(parameter_count(model)), model_forward_flops(model, 120));
    for (int threads : {1, 2}) {
      torch::set_num_threads(threads);
      const ModelInput one = random_input(c, 1, 120);
      model->eval();
      {
        torch::NoGradGuard no_grad;
        model->forward(one);
        const Timing fwd = time_ms([&] { model->forward(one); }, 30);
        std::printf("  %d thread(s): forward b1x120  %.2f ms (median %.2f)\n", threads, fwd.min_ms,
                    fwd.median_ms);
      }
      if (c.preset != "cpu") continue;  // a paper step at batch 64 takes a minute here
      model->train();
      const int64_t B = 64;
      ModelInput batch = random_input(c, B, 120);
      batch.high.slice(0, 0, B / 4).zero_();  // QADT mixes qualities in a batch
      torch::optim::AdamW opt(model->parameters(), torch::optim::AdamWOptions(1e-4));
      auto step = [&] {
        opt.zero_grad();
        loss_of(model->forward(batch), true).backward();
        opt.step();
      };
      step();
      const Timing train = time_ms(step, 8);
      std::printf("  %d thread(s): train step b64x120 (fwd+bwd+AdamW)  %.0f ms (median %.0f)\n", threads,
                  train.min_ms, train.median_ms);
    }
  }
}

}  // namespace
}  // namespace mofa

// The training loop's guarantees: a checkpoint and resume reproduce an
// uninterrupted run bit for bit, a few hundred steps on a tiny dataset lower
// the loss markedly (the whole path can learn), and the exported model loads
// with the sampler's loader.
#include <ATen/autocast_mode.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdio>
#include <filesystem>

#include "../core/disk_full.h"
#include "model/trained_model.h"
#include "train/checkpoint.h"
#include "train/model_export.h"
#include "train/trainer.h"
#include "train_fixtures.h"

namespace mofa {
namespace {

class TrainerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    corpus_ = test::tiny_corpus(16);
    std::string error;
    ASSERT_TRUE(build_train_data(corpus_, TrainDataOptions{}, &data_, &error)) << error;
    dir_ = std::filesystem::temp_directory_path() /
           ("mofa_train_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // `steps` steps of a fresh or restored trainer on its sampler's batches.
  static void run(Trainer& trainer, BatchSampler& sampler, int steps) {
    for (int i = 0; i < steps; ++i)
      trainer.train_step(sampler.next(trainer.step(), trainer.total_steps(), false));
  }
  static bool same_parameters(MofaModel& a, MofaModel& b) {
    const auto pa = a->parameters(), pb = b->parameters();
    if (pa.size() != pb.size()) return false;
    for (size_t i = 0; i < pa.size(); ++i) {
      if (!torch::equal(pa[i], pb[i])) return false;
    }
    return true;
  }

  Corpus corpus_;
  TrainData data_;
  std::filesystem::path dir_;
};

TEST_F(TrainerTest, ResumeMatchesAnUninterruptedRun) {
  const ModelConfig mc = test::tiny_model_config();  // dropout on: the global generator matters too
  const TrainConfig tc = test::tiny_train_config();
  const int total = 12;

  Trainer straight(mc, tc, data_.skeleton, data_.stats);
  straight.set_total_steps(total);
  BatchSampler straight_sampler(data_, tc, tc.seed);
  run(straight, straight_sampler, total);

  const std::string path = (dir_ / "checkpoint.pt").string();
  {
    Trainer first(mc, tc, data_.skeleton, data_.stats);
    first.set_total_steps(total);
    BatchSampler sampler(data_, tc, tc.seed);
    run(first, sampler, total / 2);
    std::string error;
    ASSERT_TRUE(save_checkpoint(path, first, sampler, {{"samples", 48}}, &error)) << error;
    test::expect_no_leftovers(path);  // the writer's temp file (path.tmp.PID) is renamed away
    // Whatever the killed process would have done next is lost.
    run(first, sampler, 2);
  }
  // A new process: configs from the checkpoint, then its state.
  CheckpointFile file;
  std::string error;
  ASSERT_TRUE(read_checkpoint(path, &file, &error)) << error;
  EXPECT_EQ(file.meta["samples"], 48);
  ModelConfig mc2;
  TrainConfig tc2;
  FeatureStats stats;
  ASSERT_TRUE(checkpoint_configs(file.meta, &mc2, &tc2, &stats, &error)) << error;
  EXPECT_EQ(stats.mean, data_.stats.mean);
  torch::manual_seed(999);  // the resumed process's global generator starts elsewhere
  Trainer resumed(mc2, tc2, data_.skeleton, stats);
  BatchSampler sampler(data_, tc2, tc2.seed + 1);
  ASSERT_TRUE(restore_checkpoint(file, &resumed, &sampler, &error)) << error;
  EXPECT_EQ(resumed.step(), total / 2);
  EXPECT_EQ(resumed.total_steps(), total);
  run(resumed, sampler, total - total / 2);

  EXPECT_TRUE(same_parameters(resumed.model(), straight.model()));
  EXPECT_TRUE(same_parameters(resumed.ema(), straight.ema()));
}

// A checkpoint write that fails as on a full disk (tests/core/disk_full.h)
// says so, names the file and leaves the previous checkpoint whole.
TEST_F(TrainerTest, AFailedCheckpointWriteKeepsThePreviousOne) {
  const TrainConfig tc = test::tiny_train_config();
  Trainer a(test::tiny_model_config(), tc, data_.skeleton, data_.stats);
  BatchSampler sampler(data_, tc, 0);
  const std::filesystem::path p = dir_ / "checkpoint.pt";
  std::string error;
  ASSERT_TRUE(save_checkpoint(p.string(), a, sampler, {}, &error)) << error;
  const std::string before = test::file_bytes(p);
  run(a, sampler, 2);
  const bool ok = test::with_file_size_limit(4096, [&] { return save_checkpoint(p.string(), a, sampler, {}, &error); });
  EXPECT_FALSE(ok);
  EXPECT_NE(error.find(p.string()), std::string::npos) << error;
  EXPECT_TRUE(test::file_bytes(p) == before);
  test::expect_no_leftovers(p);
}

// Fine-tuning a whole-pose model into one that takes partial keys: the
// keyframe encoder's mask column is shared by the J joint ones, so a whole
// key reads exactly as before, and a partial key's free joints are ignored.
TEST_F(TrainerTest, StartFromGrowsTheKeyEncoderWithoutChangingWholeKeys) {
  TrainConfig tc = test::tiny_train_config();
  const ModelConfig whole = test::tiny_model_config();
  Trainer source(whole, tc, data_.skeleton, data_.stats);
  BatchSampler sampler(data_, tc, 0);
  run(source, sampler, 2);  // weights that are not the initial ones
  ModelConfig partial = whole;
  partial.key_joints = true;
  Trainer tuned(partial, tc, data_.skeleton, data_.stats);
  std::string error;
  ASSERT_TRUE(tuned.start_from(source.model(), &error)) << error;
  const Batch b = sampler.next(0, 100, false);
  ModelInput in = source.model_input(b);
  in.key_joints = torch::Tensor();
  source.model()->eval();
  tuned.model()->eval();
  tuned.ema()->eval();
  torch::NoGradGuard no_grad;
  const ModelOutput a = source.model()->forward(in);
  const ModelOutput c = tuned.model()->forward(in);
  EXPECT_TRUE(torch::allclose(a.m2, c.m2, 1e-4, 1e-5)) << (a.m2 - c.m2).abs().max().item<float>();
  EXPECT_TRUE(torch::allclose(a.m2, tuned.ema()->forward(in).m2, 1e-4, 1e-5));
  // Holding only joint 5 of every key: the other joints' key values do not matter.
  ModelInput held = in;
  held.key_joints = torch::zeros({b.size(), b.x0.size(1), 21});
  held.key_joints.select(2, 5).copy_(b.key_mask);
  ModelInput changed = held;
  changed.keys = in.keys.clone();
  changed.keys.narrow(2, 0, 30).add_(1.0);  // joints 0-4
  EXPECT_TRUE(torch::equal(tuned.model()->forward(held).m2, tuned.model()->forward(changed).m2));
  changed.keys.narrow(2, 30, 6).add_(1.0);  // joint 5
  EXPECT_FALSE(torch::equal(tuned.model()->forward(held).m2, tuned.model()->forward(changed).m2));
  // A whole-pose model refuses a joint mask; another size is refused by name.
  EXPECT_THROW(source.model()->forward(held), c10::Error);
  ModelConfig other = whole;
  other.d_model = 16;
  Trainer small(other, tc, data_.skeleton, data_.stats);
  EXPECT_FALSE(small.start_from(source.model(), &error));
  EXPECT_NE(error.find("shape"), std::string::npos) << error;
}

TEST_F(TrainerTest, CheckpointOfAnotherModelIsRefused) {
  const TrainConfig tc = test::tiny_train_config();
  Trainer a(test::tiny_model_config(), tc, data_.skeleton, data_.stats);
  BatchSampler sampler(data_, tc, 0);
  const std::string path = (dir_ / "checkpoint.pt").string();
  std::string error;
  ASSERT_TRUE(save_checkpoint(path, a, sampler, {}, &error)) << error;
  ModelConfig bigger = test::tiny_model_config();
  bigger.d_model = 48;
  Trainer b(bigger, tc, data_.skeleton, data_.stats);
  CheckpointFile file;
  ASSERT_TRUE(read_checkpoint(path, &file, &error)) << error;
  EXPECT_FALSE(restore_checkpoint(file, &b, &sampler, &error));
  EXPECT_FALSE(read_checkpoint((dir_ / "missing.pt").string(), &file, &error));
}

// Overfitting checks, both through the real step (losses, clipping, AdamW,
// OneCycle): one fixed batch is memorised, and a few hundred steps of fresh
// batches from a tiny corpus lower the training and validation losses.
TEST_F(TrainerTest, FewHundredStepsLowerTheLossMarkedly) {
  ModelConfig mc = test::tiny_model_config();
  mc.dropout = 0.0f;
  TrainConfig tc = test::tiny_train_config();
  tc.lr_max = 3e-3;
  tc.frames = 40;
  {
    const int total = 200;
    Trainer trainer(mc, tc, data_.skeleton, data_.stats);
    trainer.set_total_steps(total);
    BatchSampler sampler(data_, tc, 3);
    const Batch fixed = sampler.next(total - 1, total, false);  // keyframe spacing of the last stage
    const double first = trainer.train_step(fixed).total;
    double last = 0.0;
    for (int i = 1; i < total; ++i) last = trainer.train_step(fixed).total;
    std::printf("one batch: loss %.4f -> %.4f\n", first, last);
    EXPECT_LT(last, 0.15 * first);
  }
  {
    const int total = 250;
    Trainer trainer(mc, tc, data_.skeleton, data_.stats);
    trainer.set_total_steps(total);
    BatchSampler sampler(data_, tc, 7);
    const std::vector<Batch> val = make_val_batches(data_, tc, 32, 1, false);
    const double val_before = trainer.evaluate_with(trainer.model(), val).total;
    double first = 0.0, last = 0.0;
    for (int i = 0; i < total; ++i) {
      const double loss = trainer.train_step(sampler.next(trainer.step(), total, false)).total;
      if (i < 25) first += loss / 25;
      if (i >= total - 25) last += loss / 25;
    }
    const double val_after = trainer.evaluate(val).total;  // EMA weights
    std::printf("fresh batches: train loss %.4f -> %.4f, val %.4f -> %.4f (EMA)\n", first, last, val_before,
                val_after);
    EXPECT_LT(last, 0.7 * first);
    EXPECT_LT(val_after, 0.6 * val_before);
  }
}

// bf16 autocast changes the arithmetic, not the objective: on the same
// batches its losses follow fp32's within a few percent over 30 steps, the
// weights stay fp32, and the loss falls.
TEST_F(TrainerTest, Bf16AutocastFollowsFp32) {
  ModelConfig mc = test::tiny_model_config();
  mc.dropout = 0.0f;
  TrainConfig tc = test::tiny_train_config();
  tc.lr_max = 3e-3;
  const int total = 30;
  std::vector<double> losses[2];
  for (int bf16 = 0; bf16 < 2; ++bf16) {
    tc.bf16 = bf16 == 1;
    Trainer trainer(mc, tc, data_.skeleton, data_.stats);
    trainer.set_total_steps(total);
    BatchSampler sampler(data_, tc, 4);
    for (int i = 0; i < total; ++i)
      losses[bf16].push_back(trainer.train_step(sampler.next(trainer.step(), total, false)).total);
    for (const auto& p : trainer.model()->parameters()) EXPECT_EQ(p.scalar_type(), torch::kFloat32);
    EXPECT_FALSE(at::autocast::is_cpu_enabled());  // the scope ended with the step
  }
  double worst = 0.0;
  for (int i = 0; i < total; ++i) worst = std::max(worst, std::abs(losses[1][i] / losses[0][i] - 1.0));
  std::printf(
      "bf16 vs fp32: worst relative loss difference %.4f over %d steps (%.3f -> %.3f vs %.3f -> %.3f)\n",
      worst, total, losses[0].front(), losses[0].back(), losses[1].front(), losses[1].back());
  EXPECT_GT(worst, 0.0);  // bf16 really ran
  EXPECT_LT(worst, 0.05);
  double first = 0.0, last = 0.0;  // bf16 learns: means of the first and last 5 steps
  for (int i = 0; i < 5; ++i) first += losses[1][i], last += losses[1][total - 1 - i];
  EXPECT_LT(last, 0.9 * first);
}

TEST_F(TrainerTest, ExportedModelLoadsWithTheSamplersLoader) {
  const ModelConfig mc = test::tiny_model_config();
  const TrainConfig tc = test::tiny_train_config();
  Trainer trainer(mc, tc, data_.skeleton, data_.stats);
  trainer.set_total_steps(2);
  BatchSampler sampler(data_, tc, 0);
  run(trainer, sampler, 2);
  const std::string path = (dir_ / "model.mofa").string();
  std::string error;
  ASSERT_TRUE(export_model(path, trainer, {{"steps", 2}}, &error)) << error;
  TrainedModel loaded;
  ASSERT_TRUE(load_trained_model(path, &loaded, &error)) << error;
  EXPECT_EQ(loaded.config.d_model, mc.d_model);
  EXPECT_EQ(loaded.skeleton.names, data_.skeleton.names);
  EXPECT_EQ(loaded.stats.mean, data_.stats.mean);
  EXPECT_EQ(loaded.training["steps"], 2);
  EXPECT_EQ(loaded.diffusion_steps, tc.diffusion_steps);
  // The EMA weights, not the raw ones.
  const auto a = loaded.model->parameters(), b = trainer.ema()->parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i]));
}

}  // namespace
}  // namespace mofa

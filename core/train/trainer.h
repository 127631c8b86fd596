// One training run's model state and its step: the model, its EMA copy,
// AdamW with OneCycleLR, and the losses. Batches come from outside
// (batch.h), so tests and the benchmark can feed their own.
//
// A step (train_step):
//   x_t = q_sample(x0, t, noise)          (B,T,C), cosine schedule
//   m1_hat, m2_hat = model(x_t, t, conditions)
//   total = weighted losses (losses.h); backward
//   clip the global gradient norm; lr and beta1 from OneCycle(step)
//   AdamW step; EMA update
//
// Data parallel: each worker passes its shard of the global batch and the
// Collective of the run. The loss denominators are the global batch's, so
// the shards' gradients sum (one bucketed all-reduce) to the gradient of the
// global batch's loss; every worker then takes the same optimiser step and
// the weights stay identical. Dropout masks come from LibTorch's generator
// seeded by (seed, step, rank): a resumed run draws the same ones, and the
// workers independent ones (so with dropout > 0 the run matches one process
// in distribution; with dropout 0, to float rounding).
#pragma once

#include <torch/torch.h>

#include <memory>

#include "clip/window.h"
#include "diffusion/schedule.h"
#include "model/mofa_model.h"
#include "train/batch.h"
#include "train/collective.h"
#include "train/losses.h"
#include "train/one_cycle.h"
#include "train/train_config.h"

namespace mofa {

class Trainer {
 public:
  // Seeds LibTorch's global generator with config.seed before building the
  // model, so the same seed gives the same initial weights (and dropout).
  // The model and its state live on `device`; batches come from the CPU.
  Trainer(const ModelConfig& model_config, const TrainConfig& config, const Skeleton& skeleton,
          const FeatureStats& stats, torch::Device device = torch::kCPU);

  // One optimiser step on `batch` (this worker's shard when `world` has
  // more than one); returns the global batch's loss terms (before the
  // step). `vote`, if given, is summed over the workers in the same
  // all-reduce (the loop's stop requests).
  LossValues train_step(const Batch& batch, Collective* world = nullptr, float* vote = nullptr);
  // Mean loss (weighted by batch size) with the EMA weights in eval mode,
  // over the workers' shards of `batches`.
  LossValues evaluate(const std::vector<Batch>& batches, Collective* world = nullptr);
  // The same with any model (the raw weights, say); no gradients.
  LossValues evaluate_with(MofaModel& model, const std::vector<Batch>& batches, Collective* world = nullptr);

  // Fine-tuning: the model and its EMA start from `source`'s weights, which
  // must be the same architecture except that a whole-pose keyframe encoder
  // may grow a mask per joint (ModelConfig::key_joints): its one mask column
  // is split evenly over the J new ones, so a whole key reads as before.
  // False with *error naming the first parameter that does not fit.
  bool start_from(MofaModel& source, std::string* error);

  // The model's input for a batch: x_t from x0, t and noise.
  ModelInput model_input(const Batch& batch) const;

  int64_t step() const { return step_; }
  void set_step(int64_t step) { step_ = step; }
  // The plan OneCycle and the curriculum span; may be set once the speed is known.
  int64_t total_steps() const { return schedule_plan_.total_steps(); }
  void set_total_steps(int64_t total_steps);
  double last_lr() const { return last_lr_; }

  MofaModel& model() { return model_; }
  MofaModel& ema() { return ema_; }
  torch::optim::AdamW& optimizer() { return *optimizer_; }
  const ModelConfig& model_config() const { return model_config_; }
  const TrainConfig& config() const { return config_; }
  const FeatureStats& stats() const { return stats_; }
  const LossContext& loss_context() const { return ctx_; }
  torch::Device device() const { return device_; }

 private:
  ModelConfig model_config_;
  TrainConfig config_;
  FeatureStats stats_;
  LossContext ctx_;
  Schedule schedule_;
  OneCycle schedule_plan_;
  torch::Device device_;
  MofaModel model_{nullptr}, ema_{nullptr};
  std::unique_ptr<torch::optim::AdamW> optimizer_;
  int64_t step_ = 0;
  double last_lr_ = 0.0;
};

}  // namespace mofa

#include "train/trainer.h"

#include <cassert>

#include "train/ema.h"

namespace mofa {

Trainer::Trainer(const ModelConfig& model_config, const TrainConfig& config, const Skeleton& skeleton,
                 const FeatureStats& stats)
    : model_config_(model_config),
      config_(config),
      stats_(stats),
      schedule_(config.diffusion_steps),
      schedule_plan_(config, 1) {
  assert(static_cast<int>(stats.mean.size()) == model_config.motion_channels());
  ctx_.skeleton = skeleton;
  ctx_.mean = torch::tensor(stats.mean, torch::kFloat32);  // (C)
  ctx_.std = torch::tensor(stats.std, torch::kFloat32);    // (C)
  ctx_.fps = kModelFps;
  ctx_.weights = config.weights;

  torch::manual_seed(config.seed);
  model_ = MofaModel(model_config);
  ema_ = MofaModel(model_config);
  copy_weights(*ema_, *model_);
  for (auto& p : ema_->parameters()) p.set_requires_grad(false);
  ema_->eval();

  torch::optim::AdamWOptions options(config.lr_max);
  options.weight_decay(config.weight_decay);
  options.betas(std::make_tuple(config.max_momentum, config.beta2));
  optimizer_ = std::make_unique<torch::optim::AdamW>(model_->parameters(), options);
}

void Trainer::set_total_steps(int64_t total_steps) { schedule_plan_ = OneCycle(config_, total_steps); }

ModelInput Trainer::model_input(const Batch& b) const {
  ModelInput in;
  in.x_t = schedule_.q_sample(b.x0, b.t, b.noise);  // (B,T,C)
  in.t = b.t;                                       // (B)
  in.keys = b.keys;                                 // (B,T,6J)
  in.key_mask = b.key_mask;                         // (B,T)
  in.traj = b.traj;                                 // (B,T,6)
  in.traj_mask = b.traj_mask;                       // (B,T,6)
  in.high = b.high;                                 // (B)
  in.valid = b.valid;                               // (B,T)
  return in;
}

LossValues Trainer::train_step(const Batch& batch) {
  model_->train();
  const double lr = schedule_plan_.lr(step_);
  const double beta1 = schedule_plan_.momentum(step_);
  for (auto& group : optimizer_->param_groups()) {
    auto& o = static_cast<torch::optim::AdamWOptions&>(group.options());
    o.lr(lr);
    o.betas(std::make_tuple(beta1, config_.beta2));
  }
  optimizer_->zero_grad();
  const ModelOutput out = model_->forward(model_input(batch));
  const LossTerms terms = compute_losses(out, batch, ctx_);
  terms.total.backward();
  last_grad_norm_ = config_.grad_clip > 0
                        ? torch::nn::utils::clip_grad_norm_(model_->parameters(), config_.grad_clip)
                        : 0.0;
  optimizer_->step();
  ema_update(*ema_, *model_, ema_decay_at(config_.ema_decay, config_.ema_warmup, step_));
  last_lr_ = lr;
  ++step_;
  return loss_values(terms);
}

LossValues Trainer::evaluate_with(MofaModel& model, const std::vector<Batch>& batches) {
  torch::NoGradGuard no_grad;
  const bool was_training = model->is_training();
  model->eval();
  LossValues sum;
  double count = 0.0;
  for (const Batch& b : batches) {
    const ModelOutput out = model->forward(model_input(b));
    const double n = static_cast<double>(b.size());
    LossValues v = loss_values(compute_losses(out, b, ctx_));
    v.rot *= n, v.traj *= n, v.vel *= n, v.acc *= n, v.joint *= n, v.foot *= n, v.total *= n;
    sum += v;
    count += n;
  }
  if (was_training) model->train();
  return count > 0 ? sum / count : sum;
}

LossValues Trainer::evaluate(const std::vector<Batch>& batches) { return evaluate_with(ema_, batches); }

}  // namespace mofa

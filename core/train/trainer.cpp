#include "train/trainer.h"

#include <ATen/autocast_mode.h>

#include <cassert>
#include <sstream>

#include "clip/contacts.h"
#include "train/ema.h"

namespace mofa {
namespace {

// splitmix64's finaliser: distinct, well-mixed seeds for (seed, step, rank).
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Autocast to bfloat16 for the scope of a forward pass: LibTorch runs
// matmuls and linears in bf16 and keeps reductions, norms and the weights
// in fp32; the backward pass follows the same casts.
class Bf16Autocast {
 public:
  Bf16Autocast(bool on, torch::Device device) : on_(on), cpu_(device.is_cpu()) {
    if (!on_) return;
    if (cpu_) {
      at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
      at::autocast::set_cpu_enabled(true);
    } else {
      at::autocast::set_autocast_gpu_dtype(at::kBFloat16);
      at::autocast::set_enabled(true);
    }
  }
  ~Bf16Autocast() {
    if (!on_) return;
    if (cpu_)
      at::autocast::set_cpu_enabled(false);
    else
      at::autocast::set_enabled(false);
    at::autocast::clear_cache();  // the bf16 copies of this step's weights
  }

 private:
  bool on_, cpu_;
};

}  // namespace

Trainer::Trainer(const ModelConfig& model_config, const TrainConfig& config, const Skeleton& skeleton,
                 const FeatureStats& stats, torch::Device device)
    : model_config_(model_config),
      config_(config),
      stats_(stats),
      schedule_(config.diffusion_steps),
      schedule_plan_(config, 1),
      device_(device) {
  assert(static_cast<int>(stats.mean.size()) == model_config.motion_channels());
  ctx_.skeleton = skeleton;
  ctx_.mean = torch::tensor(stats.mean, torch::kFloat32).to(device);  // (C)
  ctx_.std = torch::tensor(stats.std, torch::kFloat32).to(device);    // (C)
  ctx_.fps = kModelFps;
  ctx_.weights = config.weights;
  if (model_config.contact_joints > 0) {
    const std::vector<int> feet = contact_channel_joints(skeleton);
    ctx_.feet.assign(feet.begin(), feet.end());
  }
  assert(model_config.contact_joints == static_cast<int>(ctx_.feet.size()) ||
         model_config.contact_joints == 0);

  // Built on the CPU, so a seed gives the same initial weights on any device.
  torch::manual_seed(config.seed);
  model_ = MofaModel(model_config);
  ema_ = MofaModel(model_config);
  copy_weights(*ema_, *model_);
  model_->to(device);
  ema_->to(device);
  for (auto& p : ema_->parameters()) p.set_requires_grad(false);
  ema_->eval();

  torch::optim::AdamWOptions options(config.lr_max);
  options.weight_decay(config.weight_decay);
  options.betas(std::make_tuple(config.max_momentum, config.beta2));
  optimizer_ = std::make_unique<torch::optim::AdamW>(model_->parameters(), options);
}

bool Trainer::start_from(MofaModel& source, std::string* error) {
  torch::NoGradGuard no_grad;
  const auto from = source->named_parameters(/*recurse=*/true);
  auto to = model_->named_parameters(/*recurse=*/true);
  if (from.size() != to.size()) {
    *error = std::to_string(from.size()) + " parameters, the model being trained has " + std::to_string(to.size());
    return false;
  }
  const int64_t J6 = model_config_.local_channels(), J = model_config_.joints;
  for (const auto& item : to) {
    const torch::Tensor* f = from.find(item.key());
    if (f == nullptr) return *error = item.key() + ": missing", false;
    torch::Tensor value = f->to(torch::kCPU);
    torch::Tensor t = item.value();
    if (item.key() == "kpe.weight" && value.sizes() != t.sizes() && value.dim() == 2 &&
        value.size(1) == J6 + 1 && t.size(1) == J6 + J) {
      // (d,6J+1) -> (d,7J): the frame's mask column shared by the J joint ones.
      value = torch::cat({value.narrow(1, 0, J6), (value.narrow(1, J6, 1) / J).expand({value.size(0), J})}, 1);
    }
    if (value.sizes() != t.sizes()) {
      std::ostringstream shapes;
      shapes << item.key() << ": shape " << value.sizes() << ", the model being trained has " << t.sizes();
      *error = shapes.str();
      return false;
    }
    t.copy_(value.to(t.device()));
  }
  copy_weights(*ema_, *model_);
  return true;
}

void Trainer::set_total_steps(int64_t total_steps) { schedule_plan_ = OneCycle(config_, total_steps); }

ModelInput Trainer::model_input(const Batch& b) const {
  ModelInput in;
  in.x_t = schedule_.q_sample(b.x0, b.t, b.noise);  // (B,T,C)
  in.t = b.t;                                       // (B)
  in.keys = b.keys;                                 // (B,T,6J)
  in.key_mask = b.key_mask;                         // (B,T)
  if (model_config_.key_joints) in.key_joints = b.key_joints;  // (B,T,J)
  in.traj = b.traj;                                 // (B,T,6)
  in.traj_mask = b.traj_mask;                       // (B,T,6)
  in.high = b.high;                                 // (B)
  in.valid = b.valid;                               // (B,T)
  return in;
}

LossValues Trainer::train_step(const Batch& host_batch, Collective* world, float* vote) {
  model_->train();
  const double lr = schedule_plan_.lr(step_);
  const double beta1 = schedule_plan_.momentum(step_);
  for (auto& group : optimizer_->param_groups()) {
    auto& o = static_cast<torch::optim::AdamWOptions&>(group.options());
    o.lr(lr);
    o.betas(std::make_tuple(beta1, config_.beta2));
  }
  const bool parallel = world != nullptr && world->world() > 1;
  torch::manual_seed(mix(mix(config_.seed) ^ static_cast<uint64_t>(step_)) +
                     static_cast<uint64_t>(parallel ? world->rank() : 0));
  const Batch batch = to_device(host_batch, device_);
  const torch::Tensor counts = loss_counts(batch, ctx_);  // (kLossCounts)
  if (parallel) world->sum({counts});
  optimizer_->zero_grad();
  ModelOutput out;
  {
    Bf16Autocast autocast(config_.bf16, device_);
    out = model_->forward(model_input(batch));
  }
  out.m1 = out.m1.to(torch::kFloat32);  // the losses in fp32 (a no-op without autocast)
  out.m2 = out.m2.to(torch::kFloat32);
  if (out.contact.defined()) out.contact = out.contact.to(torch::kFloat32);
  const LossTerms terms = compute_losses(out, batch, ctx_, counts);
  terms.total.backward();
  torch::Tensor values = loss_tensor(terms);  // (kLossTerms) this shard's share
  if (parallel) {
    // One all-reduce: every gradient (zeros where this shard left it
    // undefined), which parameters got one anywhere, the loss shares and the
    // vote. A parameter no shard reached stays without a gradient, as in one
    // process (AdamW skips it).
    const auto params = model_->parameters();
    const int64_t P = static_cast<int64_t>(params.size());
    std::vector<torch::Tensor> parts;
    parts.reserve(P + 2);
    for (const auto& p : params) parts.push_back(p.grad().defined() ? p.grad() : torch::zeros_like(p));
    torch::Tensor reached = torch::zeros({P + 1});  // (P+1): flags, then the vote
    for (int64_t i = 0; i < P; ++i) reached[i] = params[i].grad().defined() ? 1.0f : 0.0f;
    reached[P] = vote != nullptr ? *vote : 0.0f;
    const torch::Tensor shares = values.to(torch::kFloat32);  // (kLossTerms)
    parts.push_back(reached);
    parts.push_back(shares);
    world->sum(parts);  // one float32 bucket
    const auto r = reached.accessor<float, 1>();
    for (int64_t i = 0; i < P; ++i) {
      if (r[i] > 0.0f && !params[i].grad().defined()) params[i].mutable_grad() = parts[i];
    }
    if (vote != nullptr) *vote = r[P];
    values = shares.to(torch::kFloat64);
  }
  if (config_.grad_clip > 0) torch::nn::utils::clip_grad_norm_(model_->parameters(), config_.grad_clip);
  optimizer_->step();
  ema_update(*ema_, *model_, ema_decay_at(config_.ema_decay, config_.ema_warmup, step_));
  last_lr_ = lr;
  ++step_;
  return loss_values(values);
}

LossValues Trainer::evaluate_with(MofaModel& model, const std::vector<Batch>& batches, Collective* world) {
  torch::NoGradGuard no_grad;
  const bool was_training = model->is_training();
  model->eval();
  // Per batch: the global counts and rows, then each shard's share of the
  // batch's terms weighted by the batch's global rows; two collectives in all.
  std::vector<torch::Tensor> counts;  // [batch] (kLossCounts + 1): loss_counts, then rows
  for (const Batch& b : batches) {
    const torch::Tensor rows = torch::full({1}, static_cast<double>(b.size()), torch::kFloat64);
    counts.push_back(b.size() > 0 ? torch::cat({loss_counts(b, ctx_), rows})
                                  : torch::zeros({kLossCounts + 1}, torch::kFloat64));
  }
  if (world != nullptr) world->sum(counts);
  torch::Tensor sum = torch::zeros({kLossTerms + 1}, torch::kFloat64);  // weighted terms, then rows
  for (size_t i = 0; i < batches.size(); ++i) {
    const double rows = counts[i][kLossCounts].item<double>();
    if (batches[i].size() > 0) {
      const Batch b = to_device(batches[i], device_);
      const ModelOutput out = model->forward(model_input(b));
      sum.narrow(0, 0, kLossTerms) +=
          loss_tensor(compute_losses(out, b, ctx_, counts[i].narrow(0, 0, kLossCounts))) * rows;
    }
    if (world == nullptr || world->rank() == 0) sum[kLossTerms] += rows;
  }
  if (world != nullptr) world->sum({sum});
  if (was_training) model->train();
  const double rows = sum[kLossTerms].item<double>();
  return rows > 0 ? loss_values(sum.narrow(0, 0, kLossTerms)) / rows : LossValues{};
}

LossValues Trainer::evaluate(const std::vector<Batch>& batches, Collective* world) {
  return evaluate_with(ema_, batches, world);
}

}  // namespace mofa

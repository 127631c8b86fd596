#include "train/encoder_train.h"

#include <cmath>
#include <random>

#include "clip/representation.h"
#include "clip/window.h"
#include "io/model_file_torch.h"
#include "model/motion_encoder_net.h"

namespace mofa {
namespace {

std::vector<float> random_window(const Clip& clip, int frames, std::mt19937_64& rng) {
  const int n = std::min(frames, clip.num_frames);
  const int start =
      clip.num_frames > n ? static_cast<int>(rng() % static_cast<uint64_t>(clip.num_frames - n + 1)) : 0;
  return window_features(clip, start, n);
}

// One augmented view: runs of 5 masked frames (0 = the mean once normalised)
// and Gaussian noise, on real frames only.
torch::Tensor augment(const torch::Tensor& x, const torch::Tensor& valid, const EncoderTrainOptions& o,
                      torch::Generator& gen) {
  const int64_t b = x.size(0), t = x.size(1);
  constexpr int64_t kRun = 5;
  const int64_t runs = (t + kRun - 1) / kRun;
  torch::Tensor keep = torch::rand({b, runs, 1}, gen) >= o.mask_ratio;
  keep = keep.expand({b, runs, kRun}).reshape({b, runs * kRun}).slice(1, 0, t);
  torch::Tensor noise = torch::randn(x.sizes(), gen) * o.noise_std;
  return (x + noise) * (keep & valid).unsqueeze(-1).to(torch::kFloat);
}

// Rows scaled to unit length: InfoNCE compares directions.
torch::Tensor unit_rows(const torch::Tensor& x) {
  return torch::nn::functional::normalize(x, torch::nn::functional::NormalizeFuncOptions().dim(1));
}

torch::Tensor info_nce(const torch::Tensor& a, const torch::Tensor& b, float temperature) {
  const torch::Tensor logits = unit_rows(a).matmul(unit_rows(b).t()) / temperature;
  const torch::Tensor labels = torch::arange(a.size(0));
  return 0.5 * (torch::nn::functional::cross_entropy(logits, labels) +
                torch::nn::functional::cross_entropy(logits.t(), labels));
}

}  // namespace

bool train_motion_encoder(const TrainData& data, const EncoderConfig& config, const EncoderTrainOptions& o,
                          const std::string& out_path, int save_every,
                          const std::function<bool(const EncoderTrainProgress&)>& progress,
                          std::string* error) {
  if (data.hq.empty()) return *error = "no training windows", false;
  torch::manual_seed(o.seed);
  torch::Generator gen = at::detail::createCPUGenerator(o.seed + 1);
  std::mt19937_64 rng(o.seed);
  const int channels = motion_feature_size(config.joints);
  MotionEncoderNet net(config);
  torch::optim::AdamW opt(net->parameters(), torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));

  // Fixed validation windows: the first window of up to 64 val clips.
  std::vector<std::vector<float>> val;
  for (const TrainSource& s : data.val) {
    if (val.size() >= 64) break;
    const Clip& c = data.clips[s.clip];
    val.push_back(window_features(c, 0, std::min(config.frames, c.num_frames)));
  }
  auto save = [&] {
    return save_module(out_path, *net, encoder_config_to_json(config), data.stats.mean, data.stats.std, false,
                       error);
  };
  const EncoderBatch val_batch = encoder_batch(val, channels, data.stats.mean, data.stats.std);
  auto val_top1 = [&]() -> float {
    if (val.size() < 2) return -1.0f;
    torch::NoGradGuard no_grad;
    net->eval();
    const EncoderBatch& batch = val_batch;
    torch::Generator vgen = at::detail::createCPUGenerator(12345);
    const torch::Tensor a = net->forward(augment(batch.x, batch.valid, o, vgen), batch.valid);
    const torch::Tensor b = net->forward(augment(batch.x, batch.valid, o, vgen), batch.valid);
    const torch::Tensor sim = unit_rows(a).matmul(unit_rows(b).t());
    net->train();
    return (sim.argmax(1) == torch::arange(a.size(0))).to(torch::kFloat).mean().item<float>();
  };

  net->train();
  for (int step = 1; step <= o.steps; ++step) {
    const double lr = o.lr * (0.01 + 0.99 * 0.5 * (1.0 + std::cos(M_PI * (step - 1) / std::max(1, o.steps))));
    for (auto& g : opt.param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
    std::vector<std::vector<float>> windows;
    for (int i = 0; i < o.batch; ++i) {
      const TrainSource& s = data.hq[rng() % data.hq.size()];
      windows.push_back(random_window(data.clips[s.clip], config.frames, rng));
    }
    const EncoderBatch batch = encoder_batch(windows, channels, data.stats.mean, data.stats.std);
    const torch::Tensor loss =
        info_nce(net->forward(augment(batch.x, batch.valid, o, gen), batch.valid),
                 net->forward(augment(batch.x, batch.valid, o, gen), batch.valid), o.temperature);
    opt.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(net->parameters(), 1.0);
    opt.step();
    EncoderTrainProgress p;
    p.step = step, p.steps = o.steps, p.loss = loss.item<float>();
    const bool last = step == o.steps;
    if (last || (save_every > 0 && step % save_every == 0)) {
      p.val_top1 = val_top1();
      if (!save()) return false;
    }
    if (progress && !progress(p)) return save();
  }
  return true;
}

}  // namespace mofa

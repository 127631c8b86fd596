#include "train/batch.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cassert>
#include <numeric>
#include <sstream>

#include "clip/clip_ops.h"
#include "clip/contacts.h"
#include "clip/representation.h"
#include "data/degrade.h"
#include "retarget/body_groups.h"
#include "train/curriculum.h"

namespace mofa {
namespace {

// The window as the model sees it: canonicalised, degraded for the LQ
// pool's copies (then canonicalised again: degrade moves frame 0's root).
Clip window_of(const TrainData& data, const SampleSpec& s) {
  Clip w = window_clip(data.clips[s.source.clip], s.start, s.length);
  if (s.source.degrade_seed != 0) {
    DegradeParams params;
    params.seed = s.source.degrade_seed;
    w = degrade(w, params);
    canonicalize(&w);
  }
  return w;
}

// The batch with f applied to every defined tensor.
template <class F>
Batch map_tensors(const Batch& b, F f) {
  auto g = [&](const torch::Tensor& t) { return t.defined() ? f(t) : t; };
  Batch m;
  m.x0 = g(b.x0), m.noise = g(b.noise), m.t = g(b.t), m.keys = g(b.keys), m.key_mask = g(b.key_mask);
  m.key_joints = g(b.key_joints);
  m.traj = g(b.traj), m.traj_mask = g(b.traj_mask), m.high = g(b.high), m.valid = g(b.valid);
  m.foot_contact = g(b.foot_contact);
  return m;
}

}  // namespace

Batch shard_rows(const Batch& b, Shard shard) {
  const int64_t first = shard.begin(b.size()), n = shard.end(b.size()) - first;
  return map_tensors(b, [&](const torch::Tensor& t) { return t.narrow(0, first, n); });
}

Batch to_device(const Batch& b, torch::Device device) {
  return map_tensors(b, [&](const torch::Tensor& t) { return t.to(device); });
}

SampleSpec sample_spec(const TrainData& data, const TrainSource& source, int spacing_lo,
                       const TrainConfig& config, TrainRng& rng) {
  SampleSpec s;
  s.source = source;
  const Clip& clip = data.clips[source.clip];
  assert(clip.num_frames >= 1);
  s.length = std::min(config.frames, clip.num_frames);
  s.start = static_cast<int>(uniform_int(rng, 0, clip.num_frames - s.length));
  s.keyframes = sample_keyframes(s.length, spacing_lo, config.spacing_max, rng);
  s.key_groups.assign(s.keyframes.size(), -1);
  if (config.partial_keys > 0.0f && uniform01(rng) < config.partial_keys) {
    for (int& g : s.key_groups) g = static_cast<int>(uniform_int(rng, 0, kBodyGroups - 1));
  }
  if (source.quality == Quality::kHigh) {
    s.traj_mode = sample_traj_mask_mode(config.traj_mask, rng);
    s.traj_mask.resize(static_cast<size_t>(s.length) * kTrajectorySize);
    fill_traj_mask(s.traj_mode, s.length, config.traj_mask, rng, s.traj_mask.data());
    if (s.traj_mode == TrajMaskMode::kDrawn) {
      s.drawn_every = static_cast<int>(
          uniform_int(rng, config.traj_mask.drawn_every_min, config.traj_mask.drawn_every_max));
      s.drawn_turn_deg = config.traj_mask.drawn_turn_deg;
    }
  }
  s.t = static_cast<int>(uniform_int(rng, 0, config.diffusion_steps - 1));
  return s;
}

Batch assemble_batch(const TrainData& data, const std::vector<SampleSpec>& specs, at::Generator& generator,
                     bool contacts, Shard shard) {
  const int64_t global = static_cast<int64_t>(specs.size());
  const int64_t first = shard.begin(global);
  const int64_t B = shard.end(global) - first;
  assert(global > 0);  // a shard may be empty (a short last val batch)
  const int J = data.skeleton.num_joints();
  const int local = local_feature_size(J);
  const int C = motion_feature_size(J);
  assert(static_cast<int>(data.stats.mean.size()) == C && static_cast<int>(data.stats.std.size()) == C);
  int64_t T = 0;
  for (const SampleSpec& s : specs) T = std::max<int64_t>(T, s.length);

  // Written in place: the batch's tensors, zero-initialised (padding and
  // unmasked entries stay 0).
  Batch batch;
  batch.x0 = torch::zeros({B, T, C});                          // (B,T,C)
  batch.keys = torch::zeros({B, T, local});                    // (B,T,6J)
  batch.key_mask = torch::zeros({B, T});                       // (B,T)
  batch.key_joints = torch::zeros({B, T, J});                  // (B,T,J)
  batch.traj = torch::zeros({B, T, kTrajectorySize});          // (B,T,6)
  batch.traj_mask = torch::zeros({B, T, kTrajectorySize});     // (B,T,6)
  batch.high = torch::zeros({B});                              // (B)
  batch.valid = torch::zeros({B, T});                          // (B,T)
  batch.t = torch::zeros({B}, torch::kInt64);                  // (B)
  if (contacts) batch.foot_contact = torch::zeros({B, T, J});  // (B,T,J)
  float* x0 = batch.x0.data_ptr<float>();
  float* keys = batch.keys.data_ptr<float>();
  float* key_mask = batch.key_mask.data_ptr<float>();
  float* key_joints = batch.key_joints.data_ptr<float>();
  std::vector<std::vector<int>> groups(kBodyGroups);
  for (int g = 0; g < kBodyGroups; ++g) groups[g] = body_group_joints(data.skeleton, static_cast<BodyGroup>(g));
  float* traj = batch.traj.data_ptr<float>();
  float* traj_mask = batch.traj_mask.data_ptr<float>();
  float* high = batch.high.data_ptr<float>();
  float* valid = batch.valid.data_ptr<float>();
  int64_t* steps = batch.t.data_ptr<int64_t>();
  float* contact = contacts ? batch.foot_contact.data_ptr<float>() : nullptr;
  for (int64_t b = 0; b < B; ++b) {
    const SampleSpec& s = specs[first + b];
    const bool hq = s.source.quality == Quality::kHigh;
    const Clip w = window_of(data, s);
    const std::vector<float> f = motion_features(w);  // length x C
    high[b] = hq ? 1.0f : 0.0f;
    steps[b] = s.t;
    for (int i = 0; i < s.length; ++i) {
      float* row = &x0[(b * T + i) * C];
      for (int c = 0; c < C; ++c) row[c] = (f[i * C + c] - data.stats.mean[c]) / data.stats.std[c];
      // QADT: a low-quality sample's prior has 6 fewer channels.
      if (!hq) std::fill(row + local, row + C, 0.0f);
      valid[b * T + i] = 1.0f;
    }
    for (size_t i = 0; i < s.keyframes.size(); ++i) {
      const int k = s.keyframes[i];
      key_mask[b * T + k] = 1.0f;
      std::copy_n(&x0[(b * T + k) * C], local, &keys[(b * T + k) * local]);
      float* held = &key_joints[(b * T + k) * J];
      const int g = i < s.key_groups.size() ? s.key_groups[i] : -1;
      if (g < 0 || groups[g].empty()) {
        std::fill(held, held + J, 1.0f);
      } else {
        for (int j : groups[g]) held[j] = 1.0f;
      }
    }
    if (hq && s.traj_mode == TrajMaskMode::kDrawn) {
      std::vector<float> raw, mask;
      drawn_trajectory(w, s.drawn_every, s.drawn_turn_deg, &raw, &mask);
      for (int i = 0; i < s.length; ++i) {
        for (int c = 0; c < kTrajectorySize; ++c) {
          const size_t at = static_cast<size_t>(i) * kTrajectorySize + c;
          const float m = mask[at];
          traj_mask[(b * T + i) * kTrajectorySize + c] = m;
          traj[(b * T + i) * kTrajectorySize + c] =
              m * (raw[at] - data.stats.mean[local + c]) / data.stats.std[local + c];
        }
      }
    } else if (hq) {
      for (int i = 0; i < s.length; ++i) {
        for (int c = 0; c < kTrajectorySize; ++c) {
          const float m = s.traj_mask[i * kTrajectorySize + c];
          traj_mask[(b * T + i) * kTrajectorySize + c] = m;
          traj[(b * T + i) * kTrajectorySize + c] = m * x0[(b * T + i) * C + local + c];
        }
      }
    }
    if (hq) {
      if (contacts) {
        FootContacts fc;
        std::string why;
        // A rig without foot joints simply has no contacts to hold still.
        if (foot_contacts(w, ContactParams{}, &fc, &why)) {
          for (int i = 0; i < s.length; ++i) {
            for (int j = 0; j < J; ++j) contact[(b * T + i) * J + j] = fc.joint_contact[i * J + j];
          }
        }
      }
    }
  }

  // randn locks the generator itself (its mutex is not recursive).
  torch::Tensor noise = at::randn({global, T, C}, generator, torch::kFloat32)  // (global,T,C)
                            .narrow(0, first, B)
                            .clone();  // (B,T,C)
  // Zero on padding (x_t is then exactly 0 there) and on a low-quality
  // sample's trajectory channels (its smaller prior).
  noise.mul_(batch.valid.unsqueeze(-1));                                     // (B,T,C) * (B,T,1)
  noise.narrow(2, local, kTrajectorySize).mul_(batch.high.view({B, 1, 1}));  // (B,T,6) * (B,1,1)
  batch.noise = noise;
  return batch;
}

BatchSampler::BatchSampler(const TrainData& data, const TrainConfig& config, uint64_t seed)
    : data_(data),
      config_(config),
      rng_(seed),
      generator_(at::detail::createCPUGenerator(seed ^ 0x5DEECE66Dull)) {
  auto sums = [&](const std::vector<TrainSource>& pool, std::vector<double>* out) {
    double total = 0.0;
    for (const TrainSource& s : pool) out->push_back(total += data.clips[s.clip].num_frames);
  };
  sums(data.hq, &hq_cumulative_);
  sums(data.lq, &lq_cumulative_);
  if (data.lq.empty()) {
    lq_per_batch_ = 0;
  } else if (data.hq.empty()) {
    lq_per_batch_ = config.batch;
  } else {
    lq_per_batch_ =
        std::clamp(static_cast<int>(std::lround(config.lq_ratio * config.batch)), 0, config.batch);
  }
}

const TrainSource& BatchSampler::draw(const std::vector<TrainSource>& pool,
                                      const std::vector<double>& cumulative) {
  assert(!pool.empty());
  const double u = uniform01(rng_) * cumulative.back();
  const size_t i = std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin();
  return pool[std::min(i, pool.size() - 1)];
}

std::vector<SampleSpec> BatchSampler::next_specs(int64_t step, int64_t total_steps) {
  const int lo = keyframe_spacing_min(config_, step, total_steps);
  std::vector<SampleSpec> specs;
  specs.reserve(config_.batch);
  for (int b = 0; b < config_.batch; ++b) {
    const bool from_lq = b >= config_.batch - lq_per_batch_;
    const TrainSource& source = from_lq ? draw(data_.lq, lq_cumulative_) : draw(data_.hq, hq_cumulative_);
    specs.push_back(sample_spec(data_, source, lo, config_, rng_));
  }
  return specs;
}

Batch BatchSampler::next(int64_t step, int64_t total_steps, bool contacts, Shard shard) {
  return assemble_batch(data_, next_specs(step, total_steps), generator_, contacts, shard);
}

std::string BatchSampler::cpu_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

torch::Tensor BatchSampler::generator_state() const {
  std::lock_guard<std::mutex> lock(generator_.mutex());
  return generator_.get_state();
}

bool BatchSampler::set_state(const std::string& cpu_state, const torch::Tensor& generator_state) {
  std::istringstream in(cpu_state);
  TrainRng rng;
  in >> rng;
  if (in.fail()) return false;
  rng_ = rng;
  std::lock_guard<std::mutex> lock(generator_.mutex());
  generator_.set_state(generator_state);
  return true;
}

std::vector<Batch> make_val_batches(const TrainData& data, const TrainConfig& config, int windows,
                                    uint64_t seed, bool contacts, Shard shard) {
  std::vector<Batch> batches;
  if (data.val.empty() || windows <= 0) return batches;
  TrainRng rng(seed);
  at::Generator generator = at::detail::createCPUGenerator(seed);
  const int n = static_cast<int>(data.val.size());
  std::vector<int> shuffled(n);
  std::iota(shuffled.begin(), shuffled.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(shuffled[i], shuffled[uniform_int(rng, 0, i)]);
  const int lo = config.curriculum_lo.back();
  std::vector<SampleSpec> specs;
  for (int i = 0; i < windows; ++i) {
    specs.push_back(sample_spec(data, data.val[shuffled[i % n]], lo, config, rng));
    if (static_cast<int>(specs.size()) == config.batch || i == windows - 1) {
      batches.push_back(assemble_batch(data, specs, generator, contacts, shard));
      specs.clear();
    }
  }
  return batches;
}

}  // namespace mofa

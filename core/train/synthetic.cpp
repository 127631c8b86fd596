#include "train/synthetic.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "clip/representation.h"

namespace mofa {

Skeleton synthetic_skeleton(int joints) {
  Skeleton s;
  for (int j = 0; j < joints; ++j) {
    s.names.push_back("joint" + std::to_string(j));
    s.parents.push_back(j == 0 ? -1 : (j - 1) / 2);
    s.offsets.push_back(j == 0 ? Vec3(0, 90, 0) : Vec3(0, 10, 0));
    s.end_sites.push_back(Vec3(0));
    s.has_end_site.push_back(0);
  }
  return s;
}

FeatureStats identity_stats(int channels) {
  FeatureStats s;
  s.mean.assign(channels, 0.0f);
  s.std.assign(channels, 1.0f);
  return s;
}

Batch synthetic_batch(int joints, const TrainConfig& config, int frames, uint64_t seed, bool contacts) {
  const int64_t B = config.batch, T = frames;
  const int64_t local = local_feature_size(joints), C = motion_feature_size(joints);
  TrainRng rng(seed);
  at::Generator gen = at::detail::createCPUGenerator(seed);
  const int64_t lq = std::lround(config.lq_ratio * B);
  std::vector<float> high(B), key_mask(B * T, 0.0f), traj_mask(B * T * kTrajectorySize, 0.0f);
  std::vector<int64_t> t(B);
  for (int64_t b = 0; b < B; ++b) {
    high[b] = b < B - lq ? 1.0f : 0.0f;
    t[b] = uniform_int(rng, 0, config.diffusion_steps - 1);
    for (int k : sample_keyframes(frames, config.curriculum_lo.back(), config.spacing_max, rng)) {
      key_mask[b * T + k] = 1.0f;
    }
    if (high[b] > 0) {
      fill_traj_mask(sample_traj_mask_mode(config.traj_mask, rng), frames, config.traj_mask, rng,
                     &traj_mask[b * T * kTrajectorySize]);
    }
  }
  Batch batch;
  batch.high = torch::tensor(high);                                                     // (B)
  batch.x0 = at::randn({B, T, C}, gen, torch::kFloat32);                                // (B,T,C)
  batch.x0.narrow(2, local, kTrajectorySize).mul_(batch.high.view({B, 1, 1}));          // (B,T,6)
  batch.noise = at::randn({B, T, C}, gen, torch::kFloat32);                             // (B,T,C)
  batch.noise.narrow(2, local, kTrajectorySize).mul_(batch.high.view({B, 1, 1}));       // (B,T,6)
  batch.t = torch::tensor(t, torch::kInt64);                                            // (B)
  batch.key_mask = torch::from_blob(key_mask.data(), {B, T}, torch::kFloat32).clone();  // (B,T)
  batch.keys = batch.x0.narrow(2, 0, local) * batch.key_mask.unsqueeze(-1);             // (B,T,6J)
  batch.traj_mask =
      torch::from_blob(traj_mask.data(), {B, T, kTrajectorySize}, torch::kFloat32).clone();  // (B,T,6)
  batch.traj = batch.x0.narrow(2, local, kTrajectorySize) * batch.traj_mask;                 // (B,T,6)
  batch.valid = torch::ones({B, T});                                                         // (B,T)
  if (contacts) {
    batch.foot_contact = (torch::arange(T) % 2 == 0)
                             .to(torch::kFloat32)
                             .view({1, T, 1})
                             .expand({B, T, joints})
                             .contiguous();  // (B,T,J)
  }
  return batch;
}

}  // namespace mofa

// Training batches: windows cut from the QADT pools, with their conditions
// (keyframes, trajectory mask), diffusion step and noise, as the tensors the
// model and the losses take. Everything is normalised by TrainData::stats.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "train/conditions.h"
#include "train/train_config.h"
#include "train/train_data.h"
#include "train/train_rng.h"

namespace mofa {

// T is the longest window in the batch (<= TrainConfig::frames); shorter
// windows are padded with zeros and valid = 0. Masks are float 0/1.
struct Batch {
  torch::Tensor x0;         // (B,T,C) normalised m2; trajectory channels 0 for low quality
  torch::Tensor noise;      // (B,T,C) N(0,1); trajectory channels 0 for low quality
  torch::Tensor t;          // (B) int64 diffusion step in [0, diffusion_steps)
  torch::Tensor keys;       // (B,T,6J) normalised m1 at keyframes, 0 elsewhere
  torch::Tensor key_mask;   // (B,T)
  torch::Tensor traj;       // (B,T,6) normalised t where traj_mask is set, 0 elsewhere
  torch::Tensor traj_mask;  // (B,T,6)
  torch::Tensor high;       // (B) 1 high quality, 0 low
  torch::Tensor valid;      // (B,T)
  torch::Tensor
      foot_contact;  // (B,T,J) 1 on ground-truth contact frames of foot joints; undefined unless asked
  torch::Tensor key_joints;  // (B,T,J) 1 on the joints each keyframe holds (all of them unless partial)

  int64_t size() const { return x0.defined() ? x0.size(0) : 0; }
};

// The rows of a global batch that one of `world` data-parallel workers
// computes: [begin, end), as even as integer division makes them.
struct Shard {
  int rank = 0, world = 1;
  int64_t begin(int64_t batch) const { return batch * rank / world; }
  int64_t end(int64_t batch) const { return batch * (rank + 1) / world; }
};

// The same batch with every defined tensor on `device` (no copy when it is
// already there).
Batch to_device(const Batch& batch, torch::Device device);

// `shard`'s rows of a whole batch (views, no copy).
Batch shard_rows(const Batch& batch, Shard shard);

// One window and its conditions, drawn on the CPU.
struct SampleSpec {
  TrainSource source;
  int start = 0, length = 0;
  std::vector<int> keyframes;  // frames in [0, length)
  // Per keyframe: -1 every joint, else the BodyGroup it holds (partial keys).
  std::vector<int> key_groups;
  TrajMaskMode traj_mode = TrajMaskMode::kNone;
  std::vector<float> traj_mask;  // length x 6 (high quality only; kDrawn: filled when assembled)
  int drawn_every = 0;           // kDrawn: frames between the traced points
  float drawn_turn_deg = 0.0f;   // kDrawn: TrajMaskConfig::drawn_turn_deg
  int t = 0;                     // diffusion step
};

// Draws a sample's window, keyframes (spacing from [spacing_lo,
// config.spacing_max]) and, with probability config.partial_keys, a body
// group for each, trajectory mask and diffusion step.
SampleSpec sample_spec(const TrainData& data, const TrainSource& source, int spacing_lo,
                       const TrainConfig& config, TrainRng& rng);

// Cuts the windows and builds the tensors of `shard`'s rows of the batch
// `specs` describe. T is the longest window of all specs and the noise is
// drawn for the whole batch from `generator`, so every worker's rows are
// exactly the rows a single process builds. Foot contacts are computed only
// when `contacts` is set (the foot loss is on).
Batch assemble_batch(const TrainData& data, const std::vector<SampleSpec>& specs, at::Generator& generator,
                     bool contacts, Shard shard = {});

// Draws training batches: round(lq_ratio * B) samples from the LQ pool (when
// it has sources) and the rest from the HQ pool, each source chosen with
// probability proportional to its frame count; the keyframe spacing follows
// the curriculum at `step` of `total_steps`. Its whole random state
// round-trips through state() / set_state() so a resumed run draws the same
// batches.
class BatchSampler {
 public:
  BatchSampler(const TrainData& data, const TrainConfig& config, uint64_t seed);
  // Every worker holds the same sampler and draws the same global batch;
  // each assembles its own shard.
  Batch next(int64_t step, int64_t total_steps, bool contacts, Shard shard = {});
  // The specs next() would assemble (advances the CPU random state only).
  std::vector<SampleSpec> next_specs(int64_t step, int64_t total_steps);

  std::string cpu_state() const;
  torch::Tensor generator_state() const;
  // False for a malformed CPU state string.
  bool set_state(const std::string& cpu_state, const torch::Tensor& generator_state);
  int lq_per_batch() const { return lq_per_batch_; }

 private:
  const TrainSource& draw(const std::vector<TrainSource>& pool, const std::vector<double>& cumulative);

  const TrainData& data_;
  TrainConfig config_;
  TrainRng rng_;
  mutable at::Generator generator_;                    // get_state() locks its mutex
  std::vector<double> hq_cumulative_, lq_cumulative_;  // running sums of frame counts
  int lq_per_batch_ = 0;
};

// A fixed set of validation windows (up to `windows`, cycling through the
// val sources in a seeded order) in batches of config.batch, with fixed
// conditions, t and noise from `seed`: the same numbers at every evaluation
// and in every run. Keyframe spacing is the curriculum's last stage.
std::vector<Batch> make_val_batches(const TrainData& data, const TrainConfig& config, int windows,
                                    uint64_t seed, bool contacts, Shard shard = {});

}  // namespace mofa

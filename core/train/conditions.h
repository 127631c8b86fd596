// The conditions a training sample is given: which frames are keyframes and
// which trajectory channels are known. CPU-side and per sample; the batch
// builder (batch.h) turns them into the model's mask tensors.
#pragma once

#include <vector>

#include "train/train_config.h"
#include "train/train_rng.h"

namespace mofa {

// Keyframes of a window of `length` frames: a spacing s drawn uniformly
// from [spacing_lo, spacing_hi], candidates at o, o + s, o + 2s, ... < length
// with a random offset o < min(s, length), then a random count k in [1, n]
// of the n candidates kept at random. Sorted, distinct, at least one.
std::vector<int> sample_keyframes(int length, int spacing_lo, int spacing_hi, TrainRng& rng);

// Trajectory-condition dropout (TrajMaskConfig): what part of t a
// high-quality sample is given.
enum class TrajMaskMode { kDense, kGround, kFacing, kSparse, kNone };
const char* traj_mask_mode_name(TrajMaskMode mode);

// Drawn with the config's probabilities (as weights).
TrajMaskMode sample_traj_mask_mode(const TrajMaskConfig& config, TrainRng& rng);

// Writes length x 6 floats (row-major, 1 = given) for `mode`: dense all
// channels on every frame, ground root x and z on every frame, facing x, z,
// heading and dh/dt on every frame, sparse sparse_min..sparse_max distinct
// random frames (capped at length) with x, z / x, z, heading / x, y, z,
// heading each (one in three), none nothing.
void fill_traj_mask(TrajMaskMode mode, int length, const TrajMaskConfig& config, TrainRng& rng, float* mask);

// k distinct values of [0, n), sorted (partial Fisher-Yates).
std::vector<int> sample_distinct(int n, int k, TrainRng& rng);

}  // namespace mofa

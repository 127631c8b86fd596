// The conditions a training sample is given: which frames are keyframes and
// which trajectory channels are known. CPU-side and per sample; the batch
// builder (batch.h) turns them into the model's mask tensors.
#pragma once

#include <vector>

#include "clip/clip.h"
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
enum class TrajMaskMode { kDense, kGround, kFacing, kSparse, kNone, kDrawn };

// Drawn with the config's probabilities (as weights).
TrajMaskMode sample_traj_mask_mode(const TrajMaskConfig& config, TrainRng& rng);

// Writes length x 6 floats (row-major, 1 = given) for `mode`: dense all
// channels on every frame, ground root x and z on every frame, facing x, z,
// heading and dh/dt on every frame, sparse sparse_min..sparse_max distinct
// random frames (capped at length) with x, z / x, z, heading / x, y, z,
// heading each (one in three), none nothing. drawn: nothing here; its mask
// and values come from the window's root (drawn_trajectory).
void fill_traj_mask(TrajMaskMode mode, int length, const TrajMaskConfig& config, TrainRng& rng, float* mask);

// The drawn condition of a window (TrajMaskConfig::drawn): control points
// traced off `window`'s root every `every` frames (the last where it stops,
// when it stands still for its last frames), the request's path through them
// (path/path_spline.h, as the editor builds it), and the conditions a request
// with that path gives (build_generate_conditions): length x 6 raw values
// (cm, cos/sin, rad/s) and mask.
void drawn_trajectory(const Clip& window, int every, float turn_heading_deg, std::vector<float>* traj,
                      std::vector<float>* mask);

// k distinct values of [0, n), sorted (partial Fisher-Yates).
std::vector<int> sample_distinct(int n, int k, TrainRng& rng);

}  // namespace mofa

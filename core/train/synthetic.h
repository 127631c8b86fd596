// Stand-ins for real data where only shapes and cost matter (the training
// benchmark, smoke tests): a skeleton with the right joint count and random
// batches with realistic masks. Not for learning anything.
#pragma once

#include <cstdint>

#include "clip/window.h"
#include "skeleton/skeleton.h"
#include "train/batch.h"
#include "train/train_config.h"

namespace mofa {

// `joints` joints in a binary tree under the root, 10 cm bones.
Skeleton synthetic_skeleton(int joints);

// mean 0, std 1 for every channel: features are used as they are.
FeatureStats identity_stats(int channels);

// A batch of `batch` full-length windows of N(0,1) features, lq_ratio of
// them low quality, keyframes and trajectory masks drawn as in training,
// foot contacts on every other frame when `contacts`.
Batch synthetic_batch(int joints, const TrainConfig& config, int frames, uint64_t seed, bool contacts);

}  // namespace mofa

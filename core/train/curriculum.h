// The keyframe curriculum (paper A.5): keyframe spacing is drawn from
// [lo, spacing_max] with lo stepping down ([15,20] -> [10,20] -> [5,20] ->
// [1,20] by default) in equal stages of the planned steps, from easy (dense
// keyframes) to hard (sparse ones).
#pragma once

#include <cstdint>

#include "train/train_config.h"

namespace mofa {

// Stage in [0, stages) of `step` out of `total_steps`: floor(step * stages /
// total), steps at or past the plan staying in the last stage.
int curriculum_stage(int64_t step, int64_t total_steps, int stages);

// The smallest keyframe spacing allowed at `step` (config.curriculum_lo of the stage).
int keyframe_spacing_min(const TrainConfig& config, int64_t step, int64_t total_steps);

}  // namespace mofa

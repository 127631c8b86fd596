#include "train/curriculum.h"

#include <algorithm>
#include <cassert>

namespace mofa {

int curriculum_stage(int64_t step, int64_t total_steps, int stages) {
  assert(stages >= 1);
  if (total_steps <= 0 || step <= 0) return 0;
  // step * stages stays far below 2^63 for any plan a run could make.
  const int64_t stage = step * stages / total_steps;
  return static_cast<int>(std::min<int64_t>(stage, stages - 1));
}

int keyframe_spacing_min(const TrainConfig& config, int64_t step, int64_t total_steps) {
  assert(!config.curriculum_lo.empty());
  const int stages = static_cast<int>(config.curriculum_lo.size());
  return config.curriculum_lo[curriculum_stage(step, total_steps, stages)];
}

}  // namespace mofa

// Normalisation statistics over the corpus's windows (clip/window.h cuts
// them).
#pragma once

#include <vector>

#include "clip/window.h"

namespace mofa {

// Over every window of `frames` frames starting every `stride` frames of
// each clip (clips shorter than `frames` give one window of their length).
FeatureStats window_feature_stats(const std::vector<const Clip*>& clips, int frames, int stride);

}  // namespace mofa

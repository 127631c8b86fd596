// Windows: what the model sees of a clip. A window is `frames` consecutive
// frames of a clip at the model's rate, canonicalised on its own first
// frame (on the ground at the origin, facing +Z) and turned into feature
// rows (clip/representation.h). The model at run time, the trainer, the
// normalisation statistics (data/windows.h) and the evaluation all cut
// windows here, so they agree.
#pragma once

#include <vector>

#include "clip/clip.h"

namespace mofa {

constexpr float kModelFps = 20.0f;  // the paper's protocol: 20 fps
constexpr int kWindowFrames = 120;  // 6 s

// The window [start, start + frames) of `clip`, which must be long enough,
// canonicalised; frames x motion_feature_size(J) floats.
std::vector<float> window_features(const Clip& clip, int start, int frames);

// The same window as a clip (canonicalised), for metrics and export.
Clip window_clip(const Clip& clip, int start, int frames);

// Per-channel mean and standard deviation of features, for normalising the
// model's inputs and outputs. std is floored (kMinFeatureStd) so that a
// channel that hardly varies in training is not blown up at inference.
struct FeatureStats {
  std::vector<float> mean, std;
};
constexpr float kMinFeatureStd = 1e-2f;

}  // namespace mofa

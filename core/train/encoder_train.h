// Self-supervised training of the FID motion encoder (paper C.6.1): two
// augmentations of the same window (temporal masking, Gaussian noise) form a
// positive pair, the batch's other windows the negatives, under a symmetric
// InfoNCE loss on L2-normalised features. No LibTorch in this header.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "model/motion_encoder.h"
#include "train/train_data.h"

namespace mofa {

struct EncoderTrainOptions {
  int steps = 2000;
  int batch = 64;
  double lr = 3e-4;  // AdamW, cosine decay to lr / 100
  double weight_decay = 1e-4;
  float temperature = 0.1f;
  float mask_ratio = 0.4f;  // share of frames masked (set to the mean) in each view, as runs of 5
  float noise_std = 0.2f;   // Gaussian noise on the normalised features
  uint64_t seed = 0;
};

struct EncoderTrainProgress {
  int step = 0, steps = 0;
  float loss = 0.0f;
  float val_top1 = -1.0f;  // set on validation steps: retrieval accuracy of the positive among val windows
};

// Trains on data.hq's windows (validation on data.val) and writes the
// encoder to out_path (model file with data.stats as normalisation) at the
// end and every save_every steps. progress runs after each step; false
// stops early (the model is still written). False with *error for a write
// failure or no windows.
bool train_motion_encoder(const TrainData& data, const EncoderConfig& config,
                          const EncoderTrainOptions& options, const std::string& out_path, int save_every,
                          const std::function<bool(const EncoderTrainProgress&)>& progress,
                          std::string* error);

}  // namespace mofa

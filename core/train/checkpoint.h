// Training checkpoints: everything a killed run needs to continue as if it
// had not stopped. One LibTorch archive (torch::save's format; it never
// leaves the machine it was made on, unlike the .mofa model file):
//   meta        JSON string: format, version, step, total_steps, the model
//               and train configs, normalisation, the sampler's CPU random
//               state, and whatever the caller adds (plan, samples, wall time)
//   model, ema  the module archives (parameters and buffers)
//   optimizer   AdamW's state (moments and step counts)
//   sampler_generator   the noise generator's state (dropout needs none:
//               the trainer seeds it by step)
// Written to "<path>.tmp" and renamed over <path>, so a crash while saving
// leaves the previous checkpoint intact.
#pragma once

#include <torch/torch.h>

#include <nlohmann/json.hpp>
#include <string>

#include "train/batch.h"
#include "train/trainer.h"

namespace mofa {

// 2: no "torch_rng" (version 1 files are read; their generator state is unused).
constexpr int kCheckpointVersion = 2;

// `extra` is merged into meta (its keys must not clash with the ones above).
bool save_checkpoint(const std::string& path, Trainer& trainer, const BatchSampler& sampler,
                     const nlohmann::json& extra, std::string* error);

// Reads the archive and its meta, so the caller can build a Trainer and a
// BatchSampler from meta's configs and normalisation before restoring.
struct CheckpointFile {
  torch::serialize::InputArchive archive;
  nlohmann::json meta;
};
// Tensors are mapped onto `device`, the training device.
bool read_checkpoint(const std::string& path, CheckpointFile* out, std::string* error,
                     torch::Device device = torch::kCPU);

// Model, EMA, optimiser, step, plan and random states into objects built
// from the same configs. False (with *error) on any mismatch.
bool restore_checkpoint(CheckpointFile& file, Trainer* trainer, BatchSampler* sampler, std::string* error);

// The configs and statistics stored in a checkpoint's meta.
bool checkpoint_configs(const nlohmann::json& meta, ModelConfig* model_config, TrainConfig* config,
                        FeatureStats* stats, std::string* error);

}  // namespace mofa

// A trained model as loaded from a .mofa file: the network in eval mode, its
// config, the feature statistics its inputs and outputs are normalised by,
// and the skeleton it was trained on (its features decode only with that).
// Includes LibTorch: only model/diffusion/train code includes this; the
// editor and the CLI use model/generate.h.
//
// The file's config JSON (io/model_file.h) is model_config_to_json plus two
// objects beside the config fields:
//   "training"  what the trainer wrote about the run (train/model_export.h)
//   "skeleton"  skeleton_to_json (skeleton/skeleton_json.h)
// The loader takes both out before model_config_from_json, which rejects
// unknown fields.
#pragma once

#include <torch/torch.h>

#include <nlohmann/json.hpp>
#include <string>

#include "clip/window.h"
#include "model/model_config.h"
#include "model/mofa_model.h"
#include "skeleton/skeleton.h"

namespace mofa {

// Key of the training skeleton in the model file's config.
constexpr const char* kSkeletonKey = "skeleton";
// Key of the trainer's description of the run in the model file's config.
constexpr const char* kTrainingInfoKey = "training";

struct TrainedModel {
  ModelConfig config;
  MofaModel model{nullptr};  // eval mode after loading
  FeatureStats stats;        // mean and std, config.motion_channels() each, std > 0
  Skeleton skeleton;         // config.joints joints
  nlohmann::json training;   // the "training" object; null when the file has none
  // Length of the noise schedule the model was trained with: the training
  // object's train_config.diffusion_steps, else Schedule::kDefaultSteps.
  int diffusion_steps = 1000;
};

// Reads and checks everything: the file (read_model_file: missing,
// truncated, corrupt, newer version), the config, the skeleton, the
// statistics (length = motion channels, finite, std > 0) and the tensors
// against the network the config builds (strict: none missing, none extra,
// same shapes). False with *error naming the file; *out is then untouched.
// Never throws.
bool load_trained_model(const std::string& path, TrainedModel* out, std::string* error);

// The config JSON a model file carries: model_config_to_json(config) plus
// "skeleton" and, when not null, "training".
nlohmann::json trained_model_config_json(const ModelConfig& config, const Skeleton& skeleton,
                                         const nlohmann::json& training);

// Writes `model` (f32) in the layout load_trained_model reads; for tests,
// benchmarks and exporters. False with *error naming the file.
bool save_trained_model(const std::string& path, const TrainedModel& model, std::string* error);

}  // namespace mofa

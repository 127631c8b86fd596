#include "model/trained_model.h"

#include <cmath>
#include <exception>

#include "io/model_file.h"
#include "io/model_file_torch.h"
#include "skeleton/skeleton_json.h"

namespace mofa {
namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

bool finite_stats(const std::vector<float>& v, bool positive) {
  for (float x : v) {
    if (!std::isfinite(x) || (positive && !(x > 0.0f))) return false;
  }
  return true;
}

}  // namespace

nlohmann::json trained_model_config_json(const ModelConfig& config, const Skeleton& skeleton,
                                         const nlohmann::json& training) {
  nlohmann::json j = model_config_to_json(config);
  j[kSkeletonKey] = skeleton_to_json(skeleton);
  if (!training.is_null()) j[kTrainingInfoKey] = training;
  return j;
}

bool save_trained_model(const std::string& path, const TrainedModel& model, std::string* error) {
  if (!model.model) return fail(error, path + ": no network to save");
  return save_module(path, *model.model,
                     trained_model_config_json(model.config, model.skeleton, model.training),
                     model.stats.mean, model.stats.std, /*fp16=*/false, error);
}

bool load_trained_model(const std::string& path, TrainedModel* out, std::string* error) {
  ModelFile file;
  std::string why;
  if (!read_model_file(path, &file, &why)) return fail(error, why);  // already names the file
  const std::string prefix = path + ": ";
  if (!file.config.is_object()) return fail(error, prefix + "model config: expected a JSON object");

  TrainedModel m;
  nlohmann::json config = file.config;
  if (const auto it = config.find(kTrainingInfoKey); it != config.end()) {
    m.training = *it;
    config.erase(it);
  }
  const auto skeleton = config.find(kSkeletonKey);
  if (skeleton == config.end()) {
    return fail(error, prefix +
                           "model config has no \"skeleton\" (the rig the model was trained on; a file "
                           "written before models carried it must be exported again)");
  }
  if (!skeleton_from_json(*skeleton, &m.skeleton, &why)) return fail(error, prefix + why);
  config.erase(skeleton);
  if (!model_config_from_json(config, &m.config, &why)) return fail(error, prefix + "model config: " + why);

  if (m.training.is_object()) {
    const auto tc = m.training.find("train_config");
    if (tc != m.training.end() && tc->is_object()) {
      const auto steps = tc->find("diffusion_steps");
      if (steps != tc->end()) {
        if (!steps->is_number_integer() || steps->get<int64_t>() < 1 || steps->get<int64_t>() > (1 << 20)) {
          return fail(error,
                      prefix + "training.train_config.diffusion_steps: expected an integer in [1, 1048576]");
        }
        m.diffusion_steps = steps->get<int>();
      }
    }
  }
  if (m.skeleton.num_joints() != m.config.joints) {
    return fail(error, prefix + "the skeleton has " + std::to_string(m.skeleton.num_joints()) +
                           " joints, the model config " + std::to_string(m.config.joints));
  }
  const size_t channels = static_cast<size_t>(m.config.motion_channels());
  if (file.norm_mean.size() != channels || file.norm_std.size() != channels) {
    return fail(error, prefix + "normalisation statistics have " + std::to_string(file.norm_mean.size()) +
                           " channels, the model has " + std::to_string(channels) + " (6 x " +
                           std::to_string(m.config.joints) + " joints + 6)");
  }
  if (!finite_stats(file.norm_mean, false) || !finite_stats(file.norm_std, true)) {
    return fail(error,
                prefix + "normalisation statistics: non-finite mean or non-positive standard deviation");
  }
  m.stats.mean = std::move(file.norm_mean);
  m.stats.std = std::move(file.norm_std);

  // LibTorch reports a bad config (d_model vs heads, ...) by throwing.
  try {
    m.model = MofaModel(m.config);
    if (!load_module_tensors(file.tensors, *m.model, &why)) return fail(error, prefix + why);
    m.model->eval();
  } catch (const c10::Error& e) {
    return fail(error, prefix + "cannot build the network: " + e.what_without_backtrace());
  } catch (const std::exception& e) {
    return fail(error, prefix + "cannot build the network: " + e.what());
  }
  *out = std::move(m);
  return true;
}

}  // namespace mofa

#include "train/model_export.h"

#include "io/model_file_torch.h"
#include "model/trained_model.h"

namespace mofa {

bool export_model(const std::string& path, Trainer& trainer, const nlohmann::json& training_info,
                  std::string* error) {
  nlohmann::json info = training_info;
  info["train_config"] = train_config_to_json(trainer.config());
  const nlohmann::json config =
      trained_model_config_json(trainer.model_config(), trainer.loss_context().skeleton, info);
  return save_module(path, *trainer.ema(), config, trainer.stats().mean, trainer.stats().std, /*fp16=*/false,
                     error);
}

}  // namespace mofa

// The trained model as a .mofa file (io/model_file.h) in the layout
// load_trained_model reads (model/trained_model.h): the EMA weights, the
// normalisation statistics, and as config the model config's JSON plus the
// training skeleton and one "training" object describing the run (steps,
// samples seen, wall time, data, train config).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "train/trainer.h"

namespace mofa {

bool export_model(const std::string& path, Trainer& trainer, const nlohmann::json& training_info,
                  std::string* error);

}  // namespace mofa

#include "train/checkpoint.h"

#include <sstream>

#include "io/file_io.h"
#include "model/model_config.h"

namespace mofa {
namespace {

const char kFormat[] = "mofa-train-checkpoint";

}  // namespace

bool save_checkpoint(const std::string& path, Trainer& trainer, const BatchSampler& sampler,
                     const nlohmann::json& extra, std::string* error) {
  nlohmann::json meta = extra;
  meta["format"] = kFormat;
  meta["version"] = kCheckpointVersion;
  meta["step"] = trainer.step();
  meta["total_steps"] = trainer.total_steps();
  meta["model_config"] = model_config_to_json(trainer.model_config());
  meta["train_config"] = train_config_to_json(trainer.config());
  meta["norm_mean"] = trainer.stats().mean;
  meta["norm_std"] = trainer.stats().std;
  meta["sampler_rng"] = sampler.cpu_state();
  // Serialised in memory and written by write_file_atomic: LibTorch's file
  // writer throws from its destructor when a write fails (a full disk), which
  // ends the process; ours reports it and leaves the previous checkpoint.
  std::ostringstream bytes;
  try {
    torch::serialize::OutputArchive archive;
    archive.write("meta", c10::IValue(meta.dump()));
    torch::serialize::OutputArchive model, ema, optimizer;
    trainer.model()->save(model);
    trainer.ema()->save(ema);
    trainer.optimizer().save(optimizer);
    archive.write("model", model);
    archive.write("ema", ema);
    archive.write("optimizer", optimizer);
    archive.write("sampler_generator", sampler.generator_state(), /*is_buffer=*/true);
    archive.save_to(bytes);
  } catch (const std::exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
  return write_file_atomic(path, bytes.str(), error);
}

bool read_checkpoint(const std::string& path, CheckpointFile* out, std::string* error, torch::Device device) {
  try {
    out->archive.load_from(path, device);
    c10::IValue meta;
    out->archive.read("meta", meta);
    out->meta = nlohmann::json::parse(meta.toStringRef());
  } catch (const std::exception& e) {
    *error = path + ": not a readable checkpoint: " + e.what();
    return false;
  }
  if (!out->meta.is_object() || out->meta.value("format", "") != kFormat) {
    *error = path + ": not a MoFA training checkpoint";
    return false;
  }
  if (out->meta.value("version", 0) > kCheckpointVersion) {
    *error = path + ": checkpoint version " + out->meta["version"].dump() + " is newer than this build's " +
             std::to_string(kCheckpointVersion);
    return false;
  }
  return true;
}

bool checkpoint_configs(const nlohmann::json& meta, ModelConfig* model_config, TrainConfig* config,
                        FeatureStats* stats, std::string* error) {
  std::string why;
  if (!meta.contains("model_config") || !model_config_from_json(meta["model_config"], model_config, &why)) {
    *error = "checkpoint model_config: " + why;
    return false;
  }
  if (!meta.contains("train_config") || !train_config_from_json(meta["train_config"], config, &why)) {
    *error = "checkpoint train_config: " + why;
    return false;
  }
  try {
    stats->mean = meta.at("norm_mean").get<std::vector<float>>();
    stats->std = meta.at("norm_std").get<std::vector<float>>();
  } catch (const std::exception& e) {
    *error = std::string("checkpoint normalisation: ") + e.what();
    return false;
  }
  if (static_cast<int>(stats->mean.size()) != model_config->motion_channels() ||
      stats->std.size() != stats->mean.size()) {
    *error = "checkpoint normalisation: wrong channel count";
    return false;
  }
  return true;
}

bool restore_checkpoint(CheckpointFile& file, Trainer* trainer, BatchSampler* sampler, std::string* error) {
  // Module::load resizes parameters to whatever the archive holds, so the
  // architecture is checked first, and the shapes again after loading.
  if (file.meta.value("model_config", nlohmann::json()) != model_config_to_json(trainer->model_config())) {
    *error = "checkpoint is of another model: " + file.meta.value("model_config", nlohmann::json()).dump() +
             ", this run builds " + model_config_to_json(trainer->model_config()).dump();
    return false;
  }
  std::vector<std::vector<int64_t>> shapes;
  for (const auto& p : trainer->model()->parameters()) shapes.push_back(p.sizes().vec());
  try {
    torch::serialize::InputArchive model, ema, optimizer;
    file.archive.read("model", model);
    file.archive.read("ema", ema);
    file.archive.read("optimizer", optimizer);
    trainer->model()->load(model);
    trainer->ema()->load(ema);
    trainer->optimizer().load(optimizer);
    // Version 1's "torch_rng" (LibTorch's global generator) is not needed:
    // dropout is seeded by step since version 2.
    torch::Tensor sampler_generator;
    file.archive.read("sampler_generator", sampler_generator, /*is_buffer=*/true);
    if (!sampler->set_state(file.meta.at("sampler_rng").get<std::string>(), sampler_generator.cpu())) {
      *error = "checkpoint: malformed sampler state";
      return false;
    }
  } catch (const std::exception& e) {
    *error = std::string("checkpoint does not fit this model: ") + e.what();
    return false;
  }
  const auto params = trainer->model()->parameters();
  for (size_t i = 0; i < params.size(); ++i) {
    if (params[i].sizes().vec() != shapes[i])
      return *error = "checkpoint tensors do not fit this model", false;
  }
  trainer->set_total_steps(file.meta.at("total_steps").get<int64_t>());
  trainer->set_step(file.meta.at("step").get<int64_t>());
  for (auto& p : trainer->ema()->parameters()) p.set_requires_grad(false);
  return true;
}

}  // namespace mofa

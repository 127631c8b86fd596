#include "model/motion_encoder.h"

#include "clip/representation.h"
#include "clip/window.h"
#include "io/model_file_torch.h"
#include "model/motion_encoder_net.h"

namespace mofa {

nlohmann::json encoder_config_to_json(const EncoderConfig& c) {
  return {{"kind", "motion-encoder"}, {"joints", c.joints}, {"frames", c.frames}, {"d_model", c.d_model},
          {"layers", c.layers},       {"heads", c.heads},   {"ff", c.ff},         {"features", c.features}};
}

bool encoder_config_from_json(const nlohmann::json& j, EncoderConfig* out, std::string* error) {
  if (!j.is_object() || j.value("kind", std::string()) != "motion-encoder")
    return *error = "not a motion encoder (config kind is not \"motion-encoder\")", false;
  EncoderConfig c;
  for (auto [name, field] : {std::pair<const char*, int*>{"joints", &c.joints},
                             {"frames", &c.frames},
                             {"d_model", &c.d_model},
                             {"layers", &c.layers},
                             {"heads", &c.heads},
                             {"ff", &c.ff},
                             {"features", &c.features}}) {
    if (!j.contains(name) || !j[name].is_number_integer() || j[name].get<int>() < 1 ||
        j[name].get<int>() > 4096)
      return *error = std::string("config.") + name + ": missing or out of range", false;
    *field = j[name].get<int>();
  }
  if (c.d_model % c.heads != 0) return *error = "config: d_model is not a multiple of heads", false;
  *out = c;
  return true;
}

MotionEncoderNetImpl::MotionEncoderNetImpl(const EncoderConfig& c) {
  in_ = register_module("in", torch::nn::Linear(motion_feature_size(c.joints), c.d_model));
  pos_ = register_parameter("pos", torch::randn({c.frames, c.d_model}) * 0.02);
  auto layer =
      torch::nn::TransformerEncoderLayerOptions(c.d_model, c.heads).dim_feedforward(c.ff).dropout(0.0);
  encoder_ = register_module(
      "encoder", torch::nn::TransformerEncoder(torch::nn::TransformerEncoderOptions(layer, c.layers)));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.d_model})));
  out_ = register_module("out", torch::nn::Linear(c.d_model, c.features));
}

torch::Tensor MotionEncoderNetImpl::forward(const torch::Tensor& x, const torch::Tensor& valid) {
  const int64_t t = x.size(1);
  torch::Tensor h = in_(x) + pos_.slice(0, 0, t).unsqueeze(0);
  // TransformerEncoder wants (T,B,d) and a padding mask that is true on padding.
  h = encoder_->forward(h.transpose(0, 1), torch::Tensor(), valid.logical_not()).transpose(0, 1);
  h = norm_(h);
  const torch::Tensor w = valid.to(torch::kFloat).unsqueeze(-1);
  h = (h * w).sum(1) / w.sum(1).clamp_min(1.0);
  return out_(h);
}

EncoderBatch encoder_batch(const std::vector<std::vector<float>>& windows, int channels,
                           const std::vector<float>& mean, const std::vector<float>& std) {
  int64_t t = 1;
  for (const auto& w : windows) t = std::max<int64_t>(t, static_cast<int64_t>(w.size() / channels));
  const int64_t b = static_cast<int64_t>(windows.size());
  torch::Tensor x = torch::zeros({b, t, channels});
  torch::Tensor valid = torch::zeros({b, t}, torch::kBool);
  auto xa = x.accessor<float, 3>();
  auto va = valid.accessor<bool, 2>();
  for (int64_t i = 0; i < b; ++i) {
    const int64_t frames = static_cast<int64_t>(windows[i].size() / channels);
    for (int64_t f = 0; f < frames; ++f) {
      va[i][f] = true;
      for (int c = 0; c < channels; ++c) xa[i][f][c] = (windows[i][f * channels + c] - mean[c]) / std[c];
    }
  }
  return {x, valid};
}

struct MotionEncoder::Impl {
  EncoderConfig config;
  std::vector<float> mean, std;
  MotionEncoderNet net{nullptr};
};

MotionEncoder::MotionEncoder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MotionEncoder::~MotionEncoder() = default;
const EncoderConfig& MotionEncoder::config() const { return impl_->config; }

std::unique_ptr<MotionEncoder> MotionEncoder::load(const std::string& path, std::string* error) {
  ModelFile file;
  if (!read_model_file(path, &file, error)) return nullptr;
  auto impl = std::make_unique<Impl>();
  std::string why;
  if (!encoder_config_from_json(file.config, &impl->config, &why)) return *error = path + ": " + why, nullptr;
  const size_t channels = static_cast<size_t>(motion_feature_size(impl->config.joints));
  if (file.norm_mean.size() != channels || file.norm_std.size() != channels)
    return *error = path + ": normalisation has " + std::to_string(file.norm_mean.size()) +
                    " channels, not " + std::to_string(channels),
           nullptr;
  for (float s : file.norm_std)
    if (!(s > 0)) return *error = path + ": a normalisation std is not positive", nullptr;
  impl->mean = file.norm_mean;
  impl->std = file.norm_std;
  impl->net = MotionEncoderNet(impl->config);
  if (!load_module_tensors(file.tensors, *impl->net, &why)) return *error = path + ": " + why, nullptr;
  impl->net->eval();
  return std::unique_ptr<MotionEncoder>(new MotionEncoder(std::move(impl)));
}

bool MotionEncoder::embed(const std::vector<Clip>& clips, std::vector<float>* out, std::string* error) const {
  const EncoderConfig& c = impl_->config;
  const int channels = motion_feature_size(c.joints);
  std::vector<std::vector<float>> windows;
  for (size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].num_joints() != c.joints || clips[i].num_frames < 1)
      return *error = "clip " + std::to_string(i) + ": " + std::to_string(clips[i].num_joints()) +
                      " joints and " + std::to_string(clips[i].num_frames) + " frames; the encoder takes " +
                      std::to_string(c.joints) + " joints",
             false;
    windows.push_back(window_features(clips[i], 0, std::min(clips[i].num_frames, c.frames)));
  }
  out->clear();
  c10::InferenceMode guard;
  constexpr size_t kChunk = 64;
  for (size_t begin = 0; begin < windows.size(); begin += kChunk) {
    std::vector<std::vector<float>> part(windows.begin() + begin,
                                         windows.begin() + std::min(windows.size(), begin + kChunk));
    const EncoderBatch batch = encoder_batch(part, channels, impl_->mean, impl_->std);
    const torch::Tensor f = impl_->net->forward(batch.x, batch.valid).contiguous();
    out->insert(out->end(), f.data_ptr<float>(), f.data_ptr<float>() + f.numel());
  }
  return true;
}

}  // namespace mofa

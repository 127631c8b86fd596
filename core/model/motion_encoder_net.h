// The motion encoder's network (LibTorch; only model/ and train/ include
// it): features -> linear -> + learned position -> transformer encoder
// (LibTorch's, post-norm) -> mean over real frames -> linear to the output
// features.
#pragma once

#include <torch/torch.h>

#include "model/motion_encoder.h"

namespace mofa {

class MotionEncoderNetImpl : public torch::nn::Module {
 public:
  explicit MotionEncoderNetImpl(const EncoderConfig& config);
  // x (B,T,C) normalised features, valid (B,T) bool -> (B,features).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid);

 private:
  torch::nn::Linear in_{nullptr}, out_{nullptr};
  torch::Tensor pos_;
  torch::nn::TransformerEncoder encoder_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(MotionEncoderNet);

// The batch a list of windows gives: (B,T,C) normalised features and (B,T)
// validity, T the longest window.
struct EncoderBatch {
  torch::Tensor x, valid;
};
EncoderBatch encoder_batch(const std::vector<std::vector<float>>& windows, int channels,
                           const std::vector<float>& mean, const std::vector<float>& std);

}  // namespace mofa

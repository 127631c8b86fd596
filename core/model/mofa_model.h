// The MoFA network (paper section 3.4, appendix A.2), as a LibTorch module.
// Include only from model/diffusion/train code: it pulls in <torch/torch.h>.
//
// Inputs per sample, all normalised by the model file's feature statistics:
//   x_t        (B,T,C) noisy motion, C = 6J + 6. For low-quality samples the
//              last 6 (trajectory) channels carry no information: the model
//              reads only the first 6J (QADT's two noise priors).
//   t          (B) int64 diffusion step in [0, 1000)
//   keys       (B,T,6J) keyframe local poses (m1 rows), anything where unmasked
//   key_mask   (B,T) 1 at keyframes
//   key_joints (B,T,J) 1 on the joints a keyframe constrains (partial keys);
//              only for config.key_joints models; undefined: every joint
//              of a keyframe
//   traj       (B,T,6) trajectory t, anything where unmasked
//   traj_mask  (B,T,6) 1 where a trajectory channel is given: a dense path,
//              sparse waypoints, ground x/z only (a drawn path), or all 0
//   high       (B) 1 for high-quality samples, 0 for low (trajectory replaced
//              by a learnable embedding; only the local branch is meaningful)
//   valid      (B,T) 1 for real frames, 0 for padding; padded frames never
//              change the outputs on real frames
// Outputs: m1 (B,T,6J) from the Local Motion Generator, m2 (B,T,C) from the
// Global Motion Generator; both x0 predictions. kBase has no LMG: its m1 is
// m2's first 6J channels.
#pragma once

#include <torch/torch.h>

#include "model/model_config.h"

namespace mofa {

struct ModelInput {
  torch::Tensor x_t, t, keys, key_mask, traj, traj_mask, high, valid, key_joints;
};

struct ModelOutput {
  torch::Tensor m1;       // (B,T,6J)
  torch::Tensor m2;       // (B,T,C)
  torch::Tensor contact;  // (B,T,F) foot-contact logits; undefined without config.contact_joints
};

struct PreparedInput;  // mofa_model.cpp: the inputs masked and concatenated once
class MofaModel;

// Masks may be bool, integer or float (non-zero = set). Left undefined,
// keys/key_mask mean no keyframes, traj/traj_mask no trajectory, high all
// high-quality and valid all real frames. T <= config.max_frames. Outputs
// are 0 on padded frames.
class MofaModelImpl : public torch::nn::Module {
 public:
  explicit MofaModelImpl(const ModelConfig& config);
  ModelOutput forward(const ModelInput& in);
  const ModelConfig& config() const { return config_; }

  // forward() in its two stages, public so tests can hold the first fixed:
  // encode_local runs encoders, CIM and LMRS -> the local motion features
  // (B,T,d); decode runs LMG and TAMI -> GMG on them. decode reads keys only
  // in kFusion, which is the point of the factorisation m2 ⟂ k | (t, m1).
  // forward(in) == decode(encode_local(in), in).
  torch::Tensor encode_local(const ModelInput& in);
  ModelOutput decode(const torch::Tensor& local, const ModelInput& in);

 private:
  friend double model_forward_flops(MofaModel& model, int frames);
  torch::Tensor local_features(const PreparedInput& p);
  ModelOutput generate(const torch::Tensor& local, const PreparedInput& p);

  ModelConfig config_;
  // Submodules, registered in the constructor; the ones a variant does not
  // use stay null (see mofa_model.cpp for which).
  torch::nn::Linear in_proj_{nullptr}, kpe_{nullptr};
  torch::nn::Linear step_a_{nullptr}, step_b_{nullptr};
  torch::nn::Linear gte_a_{nullptr}, gte_b_{nullptr};
  torch::Tensor traj_null_;  // (d) learnable trajectory embedding for low-quality samples
  torch::nn::ModuleList cim_{nullptr}, lmrs_{nullptr}, tami_{nullptr};
  torch::nn::Linear tami_traj_a_{nullptr}, tami_traj_b_{nullptr};
  torch::nn::LayerNorm lmg_norm_{nullptr}, gmg_norm_{nullptr};
  torch::nn::Linear lmg_{nullptr}, gmg_{nullptr}, contact_{nullptr};
  torch::Tensor pos_;        // (max_frames,d) fixed sinusoidal encoding; not a buffer: nothing to save
  double* flops_ = nullptr;  // model_forward_flops' counter while it runs
};
TORCH_MODULE(MofaModel);

// Floating-point operations of one forward pass at batch 1 and `frames`
// frames, counted from the model's matrix multiplications (linear layers and
// attention products) as the forward runs: 2 * in * out per token for a
// linear layer (bias and activations not counted), 2 * T * S * d for each of
// QK^T and AV. A high-quality sample with keys and trajectory.
double model_forward_flops(MofaModel& model, int frames);

// Number of trainable scalars.
int64_t parameter_count(MofaModel& model);

}  // namespace mofa

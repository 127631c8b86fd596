// Training hyper-parameters (paper A.3, A.5 and the lead's design notes),
// with a JSON round trip so a checkpoint and the exported model record
// exactly what a run used. No LibTorch here.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mofa {

// Weights of the terms of eq. 12 plus the terms on m2's forward kinematics
// and the contact head (train/losses.h says what each covers).
struct LossWeights {
  float rot = 1.0f;      // L_rot: local motion (m1 and m2's first 6J), every sample
  float traj = 1.0f;     // L_traj*: m2's trajectory channels, high quality only
  float vel = 1.0f;      // L_vel*: first frame differences of m2, high quality only
  float acc = 1.0f;      // L_acc*: second frame differences of m2, high quality only
  float joint = 1.0f;    // L_joint: root-relative FK joint positions (m) from m1, every sample
  float foot = 0.0f;     // global foot speed (m/s) on ground-truth contact frames, high quality only
  float gpos = 0.0f;     // global FK joint positions (cm) from m2, high quality only
  float gvel = 0.0f;     // their frame-to-frame velocity (cm/frame), high quality only
  float contact = 0.0f;  // BCE of the contact head against the capture's contacts, high quality only
};

// Trajectory-condition dropout: which part of t a high-quality sample is
// given, so one model serves dense paths, the editor's drawn ground paths
// and sparse waypoints. Probabilities need not sum to 1 (they are weights).
// The modes are the patterns requests produce (generate_conditions.h), so
// no request is outside what the model learned.
struct TrajMaskConfig {
  float dense = 0.30f;   // all 6 channels on every frame (a captured trajectory)
  float ground = 0.15f;  // root x and z on every frame (a path without facing)
  float facing = 0.15f;  // x, z, heading and dh/dt on every frame (the editor's spline)
  // sparse_min..sparse_max random frames (waypoints, keys with roots), each
  // with x, z; x, z and heading; or x, y, z and heading
  float sparse = 0.25f;
  float none = 0.15f;  // nothing
  // The path as an animator draws it (path/path_spline.h): points traced
  // off the captured root every drawn_every_min..max frames, the editor's
  // spline through them (tangent headings, the captured heading where it
  // turns more than drawn_turn_deg from the tangent: a strafe), held where
  // the capture stops; x, z, heading and dh/dt on every frame as a request
  // gives them, while the target stays the capture. 0 in runs from before.
  float drawn = 0.5f;
  int sparse_min = 2;
  int sparse_max = 10;
  int drawn_every_min = 10;
  int drawn_every_max = 40;
  float drawn_turn_deg = 45.0f;
};

struct TrainConfig {
  int batch = 64;
  int frames = 120;        // longest window (kWindowFrames)
  float lq_ratio = 0.25f;  // fraction of each batch drawn from the low-quality pool (when it has clips)

  // Keyframe curriculum (A.5): spacing drawn uniformly from [lo, spacing_max]
  // with lo stepping through curriculum_lo in equal stages of the planned steps.
  std::vector<int> curriculum_lo = {15, 10, 5, 1};
  int spacing_max = 20;

  TrajMaskConfig traj_mask;
  // Share of samples whose keys are partial: each keyframe then holds one
  // body group (retarget/body_groups.h) and leaves the other joints free.
  // Only for key_joints models; 0 in runs from before.
  float partial_keys = 0.25f;
  LossWeights weights;

  // Optimiser (A.3): AdamW with OneCycleLR and an EMA of the weights.
  double lr_max = 1e-4;
  double weight_decay = 1e-6;
  double pct_start = 0.05;        // OneCycle warm-up fraction
  double div_factor = 25.0;       // initial lr = lr_max / div_factor (PyTorch's default)
  double final_div_factor = 1e4;  // final lr = initial lr / final_div_factor (PyTorch's default)
  bool cycle_momentum = true;     // beta1 between base and max momentum, as PyTorch's OneCycleLR
  double base_momentum = 0.85;
  double max_momentum = 0.95;
  double beta2 = 0.999;
  double grad_clip = 1.0;  // max global gradient norm; <= 0 disables
  double ema_decay = 0.999;
  bool ema_warmup = true;  // decay min(ema_decay, (1 + n) / (10 + n)): short runs still get a usable EMA

  int diffusion_steps = 1000;
  uint64_t seed = 0;

  // The training forward pass under autocast to bfloat16 (matmuls in bf16,
  // oneDNN's AVX-512 BF16 kernels on this machine); master weights, their
  // gradients, AdamW, the losses and validation stay fp32.
  bool bf16 = false;
};

// "rot=1,traj=0.5,foot=1": sets the named terms (any subset, values >= 0).
// False with *error for an unknown term or a bad value.
bool parse_loss_weights(const std::string& text, LossWeights* weights, std::string* error);

nlohmann::json train_config_to_json(const TrainConfig& config);
// Missing fields keep their defaults (older checkpoints stay readable);
// present ones are checked for type and range. *error names the field.
bool train_config_from_json(const nlohmann::json& j, TrainConfig* out, std::string* error);

}  // namespace mofa

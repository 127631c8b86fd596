// Internal to model/generate.cpp: the denoiser of every request. The clip
// is covered by windows of the model's length (long_windows.h: one for a
// request that fits); at every sampler step each window's x0 is predicted
// in the frame the model was trained in (the window's own first frame at
// the origin, facing +Z) and moved back, and the windows' predictions are
// averaged where they overlap (window_weight), so the sampler sees one clip
// and there is no seam to hide afterwards (as MultiDiffusion and DiffCollage
// combine them).
//
// Where a window starts and faces: where the request puts the root on its
// first frame (path or key; x, z and heading each where given), else, for
// the first window, the request's origin facing +Z, and for the others the
// previous step's blended x0 (the known values over it). So a request moved
// and turned on the ground gives the same motion moved and turned. The
// first step has no x0 yet, so its windows run one after the other, each
// anchored on what the ones before it predicted; later steps run every
// window as one batch. x_t is moved
// into a window's frame by its signal only: x_t + sqrt(ab) (move(x0^) -
// x0^) with x0^ the previous estimate, which moves the part of x_t that is
// motion and leaves the noise as unit Gaussian (moving all of x_t would
// stretch it, the channels' scales being unequal).
#pragma once

#include <torch/torch.h>

#include <vector>

#include "diffusion/schedule.h"
#include "model/mofa_model.h"

namespace mofa {

struct LongConditions {
  // One sample's conditions over the whole clip, in the request's frame,
  // broadcast over the candidates: keys (1,T,6J) and key_mask (1,T)
  // normalised as the model reads them; traj (1,T,6) raw (cm, cos/sin) with
  // traj_mask; known (1,T,C) raw with known_mask, what imputation keeps;
  // key_joints (1,T,J) for a model that takes partial keys, else undefined.
  torch::Tensor keys, key_mask, traj, traj_mask, known, known_mask, key_joints;
};

class LongDenoiser {
 public:
  // mean, std (C): the feature statistics; window: the model's frames;
  // workers: threads that run a step's rows (windows x candidates) side by
  // side, each on its own share of them; path_guidance:
  // GenerateRequest::path_guidance.
  LongDenoiser(MofaModel model, const Schedule& schedule, torch::Tensor mean, torch::Tensor std, int window,
               LongConditions conditions, int workers, float path_guidance);

  // x_t (B,T,C) normalised, t (B) -> the blended x0 (B,T,C) normalised.
  torch::Tensor operator()(const torch::Tensor& x_t, const torch::Tensor& t);

  const torch::Tensor& last_raw() const { return last_raw_; }          // (B,T,C) the last blended x0, raw
  const torch::Tensor& last_contact() const { return last_contact_; }  // (B,T,F) its contact logits

 private:
  // Window w's start (px, pz) and heading h, each (B).
  void anchor(int w, torch::Tensor* px, torch::Tensor* pz, torch::Tensor* h) const;
  // Predicts windows `which` and adds them to sum_ (and contact_sum_).
  void run(const std::vector<int>& which, const torch::Tensor& x_t, const torch::Tensor& t, double sqrt_ab);
  // The blend of what run() added so far, known values over it; frames no
  // window has reached keep `fallback`.
  torch::Tensor blended(const torch::Tensor& fallback) const;

  MofaModel model_;
  const Schedule& schedule_;
  torch::Tensor mean_, std_;
  // The model on `in`, its rows in kForwardParts forwards shared between workers_ threads.
  ModelOutput forward(const ModelInput& in);

  int window_, offset_;  // offset_: the first trajectory channel
  int workers_;
  float guidance_;  // 1 when there is no trajectory to guide by
  std::vector<int> starts_;
  LongConditions c_;
  torch::Tensor weight_;                // (1,W,1)
  torch::Tensor estimate_;              // (B,T,C) raw x0^ of the last step, known values over it
  torch::Tensor sum_, wsum_, contact_sum_;
  torch::Tensor last_raw_, last_contact_;
};

}  // namespace mofa

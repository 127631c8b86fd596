// Samplers for an x0-predicting diffusion model, behind one small interface
// (after llama.cpp's llama_sampler_i): each lives in its own file and draws
// every random number from a torch::Generator seeded by SampleOptions::seed,
// never from the global RNG, so a seed gives bitwise the same motion.
//
//   ddpm.cpp      ancestral DDPM (Ho et al. 2020), respaced for fewer steps
//   ddim.cpp      deterministic DDIM, eta = 0 (Song et al. 2021)
//   dpmpp_2m.cpp  DPM-Solver++(2M), data prediction (Lu et al. 2022)
//
// Exact keyframes ("imputation"): where known_mask is set, every x0
// prediction is overwritten by `known` before the update, and the returned
// tensor equals `known` there bit for bit. Why that gives no pop: the known
// values enter x_t through every update (on the mask x_t is a noised copy of
// `known`), so the denoiser sees them at every noise level and the unknown
// frames are denoised against them throughout, instead of being pasted next
// to them at the end. An unconditional denoiser only reads them through the
// noise, so this pulls the neighbours part of the way to the conditional
// (see ImputationPullsNeighboursOfAnUnconditionalModel in
// tests/torch/diffusion_test.cpp); the model should also take the keyframes
// as input, as MoFA's does, and imputation then makes them exact.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "diffusion/schedule.h"

namespace mofa {

// The model: x_t (B,T,C) float32 and t (B) int64 in [0, T) -> the x0
// prediction (B,T,C). Called once per step with no gradients required.
using Denoiser = std::function<torch::Tensor(const torch::Tensor& x_t, const torch::Tensor& t)>;

struct SampleOptions {
  int steps = 35;  // clamped to [1, T]; the paper's protocol uses 35
  uint64_t seed = 0;
  // Both or neither. known (B,T,C) or broadcastable to it; known_mask the
  // same, non-zero = keep. Borrowed for the duration of sample().
  const torch::Tensor* known = nullptr;
  const torch::Tensor* known_mask = nullptr;
  // Called after each step with step in [1, steps]; return false to cancel.
  std::function<bool(int step, int steps)> on_step;
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  virtual const char* name() const = 0;
  // Returns x0 (shape) float32, or an undefined tensor when on_step cancelled.
  virtual torch::Tensor sample(const Denoiser& denoiser, torch::IntArrayRef shape,
                               const SampleOptions& options) const = 0;
};

std::unique_ptr<Sampler> make_ddpm_sampler(const Schedule& schedule, Spacing spacing = Spacing::kTime);
std::unique_ptr<Sampler> make_ddim_sampler(const Schedule& schedule, Spacing spacing = Spacing::kTime);
std::unique_ptr<Sampler> make_dpmpp_2m_sampler(const Schedule& schedule, Spacing spacing = Spacing::kLogSnr);

// "ddpm", "ddim" or "dpmpp" (model/generate_request.h's kSamplerNames);
// nullptr for any other name.
std::unique_ptr<Sampler> make_sampler(const std::string& name, const Schedule& schedule);

}  // namespace mofa

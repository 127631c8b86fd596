// What ddpm.cpp, ddim.cpp and dpmpp_2m.cpp share: the seeded generator, the
// exact-keyframes overwrite and the per-step call into the denoiser. Internal
// to core/diffusion; callers use sampler.h.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "diffusion/sampler.h"

namespace mofa {
namespace sampler_detail {

// A CPU generator of its own, so nothing else that draws random numbers
// (the global RNG, another sampler) can change this one's output.
at::Generator make_generator(uint64_t seed);

// (shape) float32 standard normal from gen.
torch::Tensor randn(torch::IntArrayRef shape, at::Generator& gen);

// The known values and mask expanded to the sample's shape once.
class Keyframes {
 public:
  Keyframes(const SampleOptions& options, torch::IntArrayRef shape);
  bool active() const { return mask_.defined(); }
  // x (B,T,C) -> (B,T,C), equal to known wherever the mask is set (a select,
  // not a blend, so the known bits come through unchanged).
  torch::Tensor apply(const torch::Tensor& x) const;

 private:
  torch::Tensor known_;  // (B,T,C) float32
  torch::Tensor mask_;   // (B,T,C) bool
};

// denoiser(x (B,T,C), t) with t broadcast to (B) int64, then the keyframe
// overwrite: the x0 every sampler update uses.
torch::Tensor predict_x0(const Denoiser& denoiser, const torch::Tensor& x, int t, const Keyframes& keys);

// on_step(step, steps) or true when there is no callback.
bool keep_going(const SampleOptions& options, int step, int steps);

}  // namespace sampler_detail
}  // namespace mofa

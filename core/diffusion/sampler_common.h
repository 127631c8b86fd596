// What ddpm.cpp, ddim.cpp and dpmpp_2m.cpp share: the chain of steps, the
// seeded generator and the exact-keyframes overwrite; each sampler supplies
// only its update. Internal to core/diffusion; callers use sampler.h.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "diffusion/sampler.h"

namespace mofa {
namespace sampler_detail {

// A CPU generator of its own, so nothing else that draws random numbers
// (the global RNG, another sampler) can change this one's output.
at::Generator make_generator(uint64_t seed);

// (shape) float32 standard normal from gen.
torch::Tensor randn(torch::IntArrayRef shape, at::Generator& gen);

// One update from timestep t to the next, s < t: x_t and the x0 predicted
// from it (both (B,T,C)) -> x_s. gen is the chain's, for a stochastic step.
using Step = std::function<torch::Tensor(int t, int s, const torch::Tensor& x, const torch::Tensor& x0,
                                         at::Generator& gen)>;

// The chain every sampler runs: x_{T-1} drawn from options.seed's generator,
// then at each of `timesteps` (descending) the denoiser's x0, with the known
// values (exact keyframes) written over it, and `step` to the next timestep;
// the last step returns that x0 (the step to clean data has no noise left).
// An undefined tensor when options.on_step cancels.
torch::Tensor run_chain(const Denoiser& denoiser, torch::IntArrayRef shape, const SampleOptions& options,
                        const std::vector<int>& timesteps, const Step& step);

}  // namespace sampler_detail
}  // namespace mofa

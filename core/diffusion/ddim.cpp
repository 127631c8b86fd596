// Deterministic DDIM (Song et al. 2021, eq. 12 with eta = 0): the x0
// prediction and the noise it implies are recombined at the next noise
// level. One seeded draw (x_{T-1}) then no randomness; timesteps uniform in
// t as in the paper.
#include <cmath>

#include "diffusion/sampler_common.h"

namespace mofa {
namespace {

class DdimSampler : public Sampler {
 public:
  DdimSampler(const Schedule& schedule, Spacing spacing) : schedule_(schedule), spacing_(spacing) {}
  const char* name() const override { return "ddim"; }

  torch::Tensor sample(const Denoiser& denoiser, torch::IntArrayRef shape,
                       const SampleOptions& options) const override {
    auto step = [&](int t, int s, const torch::Tensor& x, const torch::Tensor& x0, at::Generator&) {
      const double a_t = schedule_.sqrt_alpha_bar(t), s_t = schedule_.sqrt_one_minus_alpha_bar(t);
      const double a_s = schedule_.sqrt_alpha_bar(s), s_s = schedule_.sqrt_one_minus_alpha_bar(s);
      const torch::Tensor eps = (x - a_t * x0) / s_t;  // (B,T,C)
      return a_s * x0 + s_s * eps;                     // (B,T,C)
    };
    return sampler_detail::run_chain(denoiser, shape, options, schedule_.timesteps(options.steps, spacing_), step);
  }

 private:
  Schedule schedule_;
  Spacing spacing_;
};

}  // namespace

std::unique_ptr<Sampler> make_ddim_sampler(const Schedule& schedule, Spacing spacing) {
  return std::make_unique<DdimSampler>(schedule, spacing);
}

}  // namespace mofa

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
    using namespace sampler_detail;
    torch::NoGradGuard no_grad;
    at::Generator gen = make_generator(options.seed);
    const Keyframes keys(options, shape);
    const std::vector<int> ts = schedule_.timesteps(options.steps, spacing_);
    const int n = static_cast<int>(ts.size());

    torch::Tensor x = randn(shape, gen);  // (B,T,C) x_{T-1}
    for (int i = 0; i < n; ++i) {
      const torch::Tensor x0 = predict_x0(denoiser, x, ts[i], keys);  // (B,T,C)
      if (i + 1 == n) {
        x = x0;
      } else {
        const double a_t = schedule_.sqrt_alpha_bar(ts[i]), s_t = schedule_.sqrt_one_minus_alpha_bar(ts[i]);
        const double a_s = schedule_.sqrt_alpha_bar(ts[i + 1]);
        const double s_s = schedule_.sqrt_one_minus_alpha_bar(ts[i + 1]);
        const torch::Tensor eps = (x - a_t * x0) / s_t;  // (B,T,C)
        x = a_s * x0 + s_s * eps;                        // (B,T,C)
      }
      if (!keep_going(options, i + 1, n)) return {};
    }
    return keys.apply(x);  // (B,T,C)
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

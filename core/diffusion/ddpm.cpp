// Ancestral DDPM (Ho et al. 2020, eq. 6-7) driven by an x0 prediction. For
// fewer than T steps the chain is respaced as in Nichol & Dhariwal (2021,
// sec. 4): between consecutive timesteps t > s the step's beta is
// 1 - ab_t / ab_s, and x_s is drawn from the forward posterior
// q(x_s | x_t, x0 = x0_hat) with its own variance ("beta tilde"). That
// variance leaves out the uncertainty of x0 given x_t, which is why few-step
// DDPM undershoots the data variance; at T steps the omission vanishes.
#include <cmath>

#include "diffusion/sampler_common.h"

namespace mofa {
namespace {

class DdpmSampler : public Sampler {
 public:
  DdpmSampler(const Schedule& schedule, Spacing spacing) : schedule_(schedule), spacing_(spacing) {}
  const char* name() const override { return "ddpm"; }

  torch::Tensor sample(const Denoiser& denoiser, torch::IntArrayRef shape,
                       const SampleOptions& options) const override {
    auto step = [&](int t, int s, const torch::Tensor& x, const torch::Tensor& x0, at::Generator& gen) {
      const double ab_t = schedule_.alpha_bar(t), ab_s = schedule_.alpha_bar(s);
      const double beta = 1.0 - ab_t / ab_s;
      const double c_x0 = std::sqrt(ab_s) * beta / (1.0 - ab_t);
      const double c_xt = std::sqrt(ab_t / ab_s) * (1.0 - ab_s) / (1.0 - ab_t);
      const double sd = std::sqrt(beta * (1.0 - ab_s) / (1.0 - ab_t));
      return c_x0 * x0 + c_xt * x + sd * sampler_detail::randn(x.sizes(), gen);  // (B,T,C)
    };
    return sampler_detail::run_chain(denoiser, shape, options, schedule_.timesteps(options.steps, spacing_), step);
  }

 private:
  Schedule schedule_;
  Spacing spacing_;
};

}  // namespace

std::unique_ptr<Sampler> make_ddpm_sampler(const Schedule& schedule, Spacing spacing) {
  return std::make_unique<DdpmSampler>(schedule, spacing);
}

}  // namespace mofa

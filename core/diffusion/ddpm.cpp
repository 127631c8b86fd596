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
        // The step to clean data has zero variance and mean x0.
        x = x0;
      } else {
        const double ab_t = schedule_.alpha_bar(ts[i]), ab_s = schedule_.alpha_bar(ts[i + 1]);
        const double beta = 1.0 - ab_t / ab_s;
        const double c_x0 = std::sqrt(ab_s) * beta / (1.0 - ab_t);
        const double c_xt = std::sqrt(ab_t / ab_s) * (1.0 - ab_s) / (1.0 - ab_t);
        const double sd = std::sqrt(beta * (1.0 - ab_s) / (1.0 - ab_t));
        x = c_x0 * x0 + c_xt * x + sd * randn(shape, gen);  // (B,T,C)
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

std::unique_ptr<Sampler> make_ddpm_sampler(const Schedule& schedule, Spacing spacing) {
  return std::make_unique<DdpmSampler>(schedule, spacing);
}

}  // namespace mofa

// DPM-Solver++(2M) (Lu et al. 2022, "DPM-Solver++", Algorithm 2), the
// multistep second-order solver of the probability-flow ODE in data
// prediction form. With alpha = sqrt(ab), sigma = sqrt(1 - ab),
// lambda = log(alpha / sigma) and h = lambda_s - lambda_t for a step t -> s:
//   x_s = (sigma_s / sigma_t) x_t - alpha_s (e^{-h} - 1) D
//   D   = x0_t                                          first step
//   D   = (1 + 1/(2r)) x0_t - 1/(2r) x0_prev,  r = h_prev / h   otherwise
// The step to clean data (sigma = 0, h = inf) is x0 itself, as in
// k-diffusion's sample_dpmpp_2m.
// Spacing: uniform in log-SNR by default (Schedule::timesteps, kLogSnr).
// On the Gaussian toy of tests/torch/diffusion_test.cpp its RMS error
// against the exact ODE solution at 35 steps is 0.36e-2 against 1.7e-2 for
// uniform-in-time steps (and 2.2e-2 for DDIM); uniform in t leaves large
// lambda jumps at both ends of the cosine schedule, where the second-order
// correction is least accurate.
#include <cmath>

#include "diffusion/sampler_common.h"

namespace mofa {
namespace {

class DpmppSampler : public Sampler {
 public:
  DpmppSampler(const Schedule& schedule, Spacing spacing) : schedule_(schedule), spacing_(spacing) {}
  const char* name() const override { return "dpmpp"; }

  torch::Tensor sample(const Denoiser& denoiser, torch::IntArrayRef shape,
                       const SampleOptions& options) const override {
    torch::Tensor x0_prev;  // (B,T,C)
    double h_prev = 0.0;
    auto step = [&](int t, int s, const torch::Tensor& x, const torch::Tensor& x0, at::Generator&) {
      const double h = schedule_.lambda(s) - schedule_.lambda(t);
      const double ratio = schedule_.sqrt_one_minus_alpha_bar(s) / schedule_.sqrt_one_minus_alpha_bar(t);
      const double c = -schedule_.sqrt_alpha_bar(s) * std::expm1(-h);
      torch::Tensor d = x0;  // (B,T,C)
      if (x0_prev.defined()) {
        const double k = 1.0 / (2.0 * (h_prev / h));
        d = (1.0 + k) * x0 - k * x0_prev;  // (B,T,C)
      }
      h_prev = h;
      x0_prev = x0;
      return ratio * x + c * d;  // (B,T,C)
    };
    return sampler_detail::run_chain(denoiser, shape, options, schedule_.timesteps(options.steps, spacing_), step);
  }

 private:
  Schedule schedule_;
  Spacing spacing_;
};

}  // namespace

std::unique_ptr<Sampler> make_dpmpp_2m_sampler(const Schedule& schedule, Spacing spacing) {
  return std::make_unique<DpmppSampler>(schedule, spacing);
}

}  // namespace mofa

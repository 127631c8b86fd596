// The noise schedule shared by training and every sampler: the cosine
// alpha-bar of Nichol & Dhariwal (2021), "Improved DDPM", eq. 17, with
// s = 0.008 and betas clipped at 0.999, over T discrete steps (T = 1000 in
// the MoFA paper). Index t in [0, T) is "t + 1 steps of noise": alpha_bar(0)
// is just below 1, alpha_bar(T - 1) is ~0, and "clean" (alpha_bar = 1) has no
// index; samplers treat it as the step after t = 0.
// Coefficients are kept in double so that 1 - alpha_bar near t = 0 and the
// log-SNR near t = T - 1 keep their digits; tensors are float32.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

namespace mofa {

// How a sampler with fewer steps than T picks its timesteps.
enum class Spacing {
  kTime,    // uniform in t: round(linspace(T - 1, 0, steps))
  kLogSnr,  // uniform in lambda between lambda(T - 1) and lambda(0), see timesteps()
};

class Schedule {
 public:
  static constexpr int kDefaultSteps = 1000;
  static constexpr double kCosineOffset = 0.008;
  static constexpr double kMaxBeta = 0.999;

  explicit Schedule(int num_steps = kDefaultSteps);

  int num_steps() const { return static_cast<int>(beta_.size()); }
  // All take t in [0, T) and assert it.
  double beta(int t) const;
  double alpha_bar(int t) const;
  double sqrt_alpha_bar(int t) const;
  double sqrt_one_minus_alpha_bar(int t) const;
  // lambda(t) = log(sqrt(alpha_bar) / sqrt(1 - alpha_bar)), half the log-SNR
  // as in Lu et al. (2022); strictly decreasing in t.
  double lambda(int t) const;

  // The closed form the discrete schedule comes from: f(u) / f(0) with
  // f(u) = cos^2(((u + s) / (1 + s)) * pi / 2), u in [0, 1]. Without clipping
  // alpha_bar(t) == cosine_alpha_bar((t + 1) / T).
  static double cosine_alpha_bar(double u);

  // Forward process: sqrt(ab_t) * x0 + sqrt(1 - ab_t) * noise.
  // x0, noise (B,T,C) float; t (B) int64 in [0, T). Returns (B,T,C).
  torch::Tensor q_sample(const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise) const;

  // `steps` strictly decreasing timesteps starting at T - 1 and ending at 0
  // (for steps >= 2), where a sampler evaluates the denoiser. steps is clamped
  // to [1, T]; steps == T gives every t. For kLogSnr each target lambda maps to
  // the t with the nearest lambda; collisions (where one discrete step spans
  // several targets, as at the clipped last beta) are pushed to the next
  // free t so the count is exact.
  std::vector<int> timesteps(int steps, Spacing spacing) const;

 private:
  std::vector<double> beta_;
  std::vector<double> alpha_bar_;
};

}  // namespace mofa

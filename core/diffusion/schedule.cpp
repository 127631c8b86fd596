#include "diffusion/schedule.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mofa {

Schedule::Schedule(int num_steps) {
  assert(num_steps >= 1);
  beta_.resize(num_steps);
  alpha_bar_.resize(num_steps);
  // Betas from the ratio of consecutive closed-form values, then a cumulative
  // product, as in improved-diffusion's betas_for_alpha_bar: the clip only
  // bites at the last step, where f -> 0 would make beta 1 and x_T lose its
  // last trace of x0 (and lambda(T - 1) become -inf).
  double prod = 1.0;
  for (int t = 0; t < num_steps; ++t) {
    const double a = cosine_alpha_bar(static_cast<double>(t) / num_steps);
    const double b = cosine_alpha_bar(static_cast<double>(t + 1) / num_steps);
    beta_[t] = std::min(1.0 - b / a, kMaxBeta);
    prod *= 1.0 - beta_[t];
    alpha_bar_[t] = prod;
  }
}

double Schedule::cosine_alpha_bar(double u) {
  const double half_pi = 1.5707963267948966;
  const double f0 = std::cos(kCosineOffset / (1.0 + kCosineOffset) * half_pi);
  const double fu = std::cos((u + kCosineOffset) / (1.0 + kCosineOffset) * half_pi);
  return (fu * fu) / (f0 * f0);
}

double Schedule::beta(int t) const {
  assert(t >= 0 && t < num_steps());
  return beta_[t];
}

double Schedule::alpha_bar(int t) const {
  assert(t >= 0 && t < num_steps());
  return alpha_bar_[t];
}

double Schedule::sqrt_alpha_bar(int t) const { return std::sqrt(alpha_bar(t)); }

double Schedule::sqrt_one_minus_alpha_bar(int t) const { return std::sqrt(1.0 - alpha_bar(t)); }

double Schedule::lambda(int t) const {
  const double ab = alpha_bar(t);
  return 0.5 * (std::log(ab) - std::log1p(-ab));
}

torch::Tensor Schedule::q_sample(const torch::Tensor& x0, const torch::Tensor& t,
                                 const torch::Tensor& noise) const {
  assert(x0.dim() >= 1 && t.dim() == 1 && t.size(0) == x0.size(0));
  // Gather per-batch coefficients on the CPU in double, then cast to x0's
  // dtype: (B) -> (B,1,...,1) so they broadcast over (B,T,C).
  const torch::Tensor ab = torch::from_blob(const_cast<double*>(alpha_bar_.data()), {num_steps()},
                                            torch::TensorOptions().dtype(torch::kFloat64));
  const torch::Tensor abt = ab.index_select(0, t.to(torch::kCPU, torch::kLong));  // (B)
  std::vector<int64_t> view(x0.dim(), 1);
  view[0] = x0.size(0);
  const torch::Tensor a = abt.sqrt().view(view).to(x0.options());          // (B,1,1)
  const torch::Tensor s = (1.0 - abt).sqrt().view(view).to(x0.options());  // (B,1,1)
  return a * x0 + s * noise;                                               // (B,T,C)
}

std::vector<int> Schedule::timesteps(int steps, Spacing spacing) const {
  const int n = num_steps();
  steps = std::clamp(steps, 1, n);
  std::vector<int> out(steps);
  if (steps == 1) {
    out[0] = n - 1;
    return out;
  }
  if (spacing == Spacing::kTime) {
    // linspace(T - 1, 0, steps) rounded is strictly decreasing when steps <= T.
    for (int i = 0; i < steps; ++i) {
      out[i] = static_cast<int>(std::lround((n - 1) * (1.0 - static_cast<double>(i) / (steps - 1))));
    }
    return out;
  }
  // The first step stays at T - 1, where x_t is pure noise; the grid starts
  // at lambda(T - 2) because the clipped last beta puts lambda(T - 1) ~3.2
  // below its neighbour, which would waste the first few targets on a
  // single discrete step.
  out[0] = n - 1;
  if (steps == 2) {
    out[1] = 0;
    return out;
  }
  const double lo = lambda(n - 2), hi = lambda(0);
  for (int i = 1; i < steps; ++i) {
    const double target = lo + (hi - lo) * static_cast<double>(i - 1) / (steps - 2);
    // lambda is decreasing in t: find the first t with lambda(t) <= target,
    // then take whichever neighbour is nearer.
    int a = 0, b = n - 1;
    while (a < b) {
      const int m = (a + b) / 2;
      if (lambda(m) <= target) {
        b = m;
      } else {
        a = m + 1;
      }
    }
    int t = a;
    if (t > 0 && std::abs(lambda(t - 1) - target) < std::abs(lambda(t) - target)) --t;
    // Strictly decreasing, and leave one distinct t for every later step.
    out[i] = std::clamp(t, steps - 1 - i, out[i - 1] - 1);
  }
  return out;
}

}  // namespace mofa

#include "train/one_cycle.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mofa {

double anneal_cos(double start, double end, double pct) {
  const double pi = 3.14159265358979323846;
  return end + (start - end) / 2.0 * (std::cos(pi * pct) + 1.0);
}

OneCycle::OneCycle(const TrainConfig& c, int64_t total_steps)
    : max_lr_(c.lr_max),
      pct_start_(c.pct_start),
      div_factor_(c.div_factor),
      final_div_factor_(c.final_div_factor),
      cycle_momentum_(c.cycle_momentum),
      base_momentum_(c.base_momentum),
      max_momentum_(c.max_momentum),
      total_steps_(std::max<int64_t>(1, total_steps)) {}

double OneCycle::phase_value(int64_t step, double warm_start, double peak, double anneal_end) const {
  const double s = static_cast<double>(std::clamp<int64_t>(step, 0, total_steps_ - 1));
  const double warm_end = peak_step();
  const double last = static_cast<double>(total_steps_ - 1);
  // PyTorch divides by the phase length unguarded; a zero-length phase (a
  // plan of a step or two) is taken as already finished.
  auto pct = [](double x, double a, double b) { return b > a ? (x - a) / (b - a) : 1.0; };
  if (s <= warm_end) return anneal_cos(warm_start, peak, pct(s, 0.0, warm_end));
  return anneal_cos(peak, anneal_end, pct(s, warm_end, last));
}

double OneCycle::lr(int64_t step) const { return phase_value(step, initial_lr(), max_lr_, min_lr()); }

double OneCycle::momentum(int64_t step) const {
  if (!cycle_momentum_) return max_momentum_;
  return phase_value(step, max_momentum_, base_momentum_, max_momentum_);
}

}  // namespace mofa

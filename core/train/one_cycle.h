// OneCycleLR as PyTorch's torch.optim.lr_scheduler.OneCycleLR with
// anneal_strategy="cos" and three_phase=False: the learning rate rises from
// max_lr / div_factor to max_lr over the first pct_start of the steps, then
// falls to that initial value / final_div_factor at the last step, both by
// half a cosine. With cycle_momentum, Adam's beta1 moves the opposite way
// between max_momentum and base_momentum. Step k is the k-th optimiser step
// (0-based), as PyTorch's scheduler after k calls of step().
#pragma once

#include <cstdint>

#include "train/train_config.h"

namespace mofa {

class OneCycle {
 public:
  OneCycle(const TrainConfig& config, int64_t total_steps);

  // Steps past the plan stay at the final value (PyTorch raises instead).
  double lr(int64_t step) const;
  double momentum(int64_t step) const;  // beta1; max_momentum always when not cycling
  int64_t total_steps() const { return total_steps_; }
  double initial_lr() const { return max_lr_ / div_factor_; }
  double min_lr() const { return initial_lr() / final_div_factor_; }
  // PyTorch's end of the warm-up phase: pct_start * total_steps - 1.
  double peak_step() const { return pct_start_ * total_steps_ - 1.0; }

 private:
  // warm_start -> peak over the warm-up, peak -> anneal_end after it.
  double phase_value(int64_t step, double warm_start, double peak, double anneal_end) const;

  double max_lr_, pct_start_, div_factor_, final_div_factor_;
  bool cycle_momentum_;
  double base_momentum_, max_momentum_;
  int64_t total_steps_;
};

// PyTorch's _annealing_cos: end + (start - end) / 2 * (cos(pi * pct) + 1).
double anneal_cos(double start, double end, double pct);

}  // namespace mofa

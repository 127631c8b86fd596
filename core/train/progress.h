// The terminal progress line: step, loss, samples/s and ETA, with a bar.
// Formatting only; the caller decides where it goes (a "\r"-rewritten line
// on a terminal, a plain line every N steps otherwise).
#pragma once

#include <cstdint>
#include <string>

namespace mofa {

// "42s", "3:07", "1:02:03", "2d 3:04:05"; "?" for a negative or non-finite time.
std::string format_duration(double seconds);

struct ProgressInfo {
  int64_t step = 0, total = 0;
  double loss = 0.0;
  double samples_per_s = 0.0;
  double eta_s = -1.0;  // < 0: unknown yet
  double lr = 0.0;
};

// "step 1200/50000 [####------] loss 0.4321 lr 9.8e-05 83.2 samples/s ETA 1:02:03";
// no bar when bar_width is 0.
std::string progress_line(const ProgressInfo& info, int bar_width);

// Smoothed seconds per step (exponential average, recent steps weighted
// more, so the ETA follows a machine that speeds up or slows down).
class StepTimer {
 public:
  explicit StepTimer(double alpha = 0.05) : alpha_(alpha) {}
  void add(double seconds) { mean_ = count_++ == 0 ? seconds : (1 - alpha_) * mean_ + alpha_ * seconds; }
  double seconds_per_step() const { return mean_; }
  int64_t count() const { return count_; }

 private:
  double alpha_;
  double mean_ = 0.0;
  int64_t count_ = 0;
};

}  // namespace mofa

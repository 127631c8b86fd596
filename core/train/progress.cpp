#include "train/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mofa {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const int64_t s = static_cast<int64_t>(std::llround(seconds));
  char buf[48];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%llds", static_cast<long long>(s));
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", static_cast<long long>(s / 60),
                  static_cast<long long>(s % 60));
  } else if (s < 86400) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", static_cast<long long>(s / 3600),
                  static_cast<long long>(s / 60 % 60), static_cast<long long>(s % 60));
  } else {
    std::snprintf(buf, sizeof buf, "%lldd %lld:%02lld:%02lld", static_cast<long long>(s / 86400),
                  static_cast<long long>(s / 3600 % 24), static_cast<long long>(s / 60 % 60),
                  static_cast<long long>(s % 60));
  }
  return buf;
}

std::string progress_line(const ProgressInfo& p, int bar_width) {
  std::string bar;
  if (bar_width > 0) {
    const double frac = p.total > 0 ? std::clamp(static_cast<double>(p.step) / p.total, 0.0, 1.0) : 0.0;
    const int filled = static_cast<int>(std::floor(frac * bar_width));
    bar = " [" + std::string(filled, '#') + std::string(bar_width - filled, '-') + "]";
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "step %lld/%lld%s loss %.4f lr %.2e %.1f samples/s ETA %s",
                static_cast<long long>(p.step), static_cast<long long>(p.total), bar.c_str(), p.loss, p.lr,
                p.samples_per_s, p.eta_s < 0 ? "?" : format_duration(p.eta_s).c_str());
  return buf;
}

}  // namespace mofa

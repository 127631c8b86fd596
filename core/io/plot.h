// A tiny line-plot renderer for the loss curves: axes, a log-scale (or
// linear) y axis with decade grid lines, x ticks, labels in a built-in 5x7
// pixel font, one colour per series and a legend. RGB pixels for png.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mofa {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

struct PlotSeries {
  std::string name;
  Rgb colour;
  std::vector<double> x, y;  // same length; non-finite (and, on a log axis, non-positive) points are skipped
};

struct PlotOptions {
  int width = 720, height = 420;
  bool log_y = true;
  std::string x_label = "step";
};

// width * height * 3 bytes, rows top to bottom. Empty series draw axes only.
std::vector<uint8_t> render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

// A compact tick label: 1500 -> "1.5k", 0.001 -> "1e-3".
std::string tick_label(double value);

}  // namespace mofa

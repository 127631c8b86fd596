#include "io/plot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace mofa {
namespace {

// 5x7 glyphs, one string of 7 rows of 5 pixels each ('#' = ink).
struct Glyph {
  char c;
  const char* rows;
};
const Glyph kFont[] = {
    {'0', " ### #   ##  ### # ###  ##   # ### "}, {'1', "  #   ##    #    #    #    #   ### "},
    {'2', " ### #   #    #   #   #   #   #####"}, {'3', "#####   #   #     #     ##   # ### "},
    {'4', "   #   ##  # # #  # #####   #    # "}, {'5', "######    ####     #    ##   # ### "},
    {'6', "  ##  #   #    #### #   ##   # ### "}, {'7', "#####    #   #   #   #    #    #   "},
    {'8', " ### #   ##   # ### #   ##   # ### "}, {'9', " ### #   ##   # ####    #   #  ##  "},
    {'.', "                          ##   ##  "}, {'-', "                ###                "},
    {'e', "           ### #   #######     ### "}, {'k', "#    #    #  # # #  ##   # #  #  # "},
    {'M', "#   ### ### # ##   ##   ##   ##   #"}, {'t', " #    #   ###   #    #    #  #  ## "},
    {'r', "          # ## ##  ##    #    #    "}, {'a', "           ###     # #####   # ####"},
    {'i', "  #        ##    #    #    #   ### "}, {'n', "          # ## ##  ##   ##   ##   #"},
    {'v', "          #   ##   ##   # # #   #  "}, {'l', " ##    #    #    #    #    #   ### "},
    {'s', "           #####     ###     ##### "}, {'p', "          #### #   ##### #    #    "},
    {'o', "           ### #   ##   ##   # ### "}, {'g', "           #####   # ####    # ### "},
    {'y', "          #   ##   # ####    # ### "}, {'c', "           ### #    #    #   # ### "},
    {'u', "          #   ##   ##   ##  ## ## #"}, {'w', "          #   ##   ## # ## # # # # "},
    {'_', "                              #####"},
    {'b', "#    #    # ## ##  ##   ##   ##### "}, {'d', "    #    # ## ##  ###   ##   # ####"},
    {'f', "  ##  #  # #   ###   #    #    #   "}, {'h', "#    #    # ## ##  ##   ##   ##   #"},
    {'j', "   #        ##    #    # #  #  ##  "}, {'m', "          ## # # # ## # ##   ##   #"},
    {'q', "           ## ##  ## ####    #    #"}, {'x', "          #   # # #   #   # # #   #"},
    {'z', "          #####   #   #   #   #####"}, {'(', "   #   #   #    #    #     #     # "},
    {')', " #     #     #    #    #   #   #   "}, {'%', "##   ##  #   #   #   #   #  ##   ##"},
    {'+', "       #    #  #####  #    #       "}, {'=', "          #####     #####          "},
    {'/', "         #   #   #   #   #         "}, {'^', "  #   # # #   #                    "},
    {',', "                     ##    #   #   "}, {':', "      ##   ##        ##   ##       "},
};

class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h), px_(static_cast<size_t>(w) * h * 3, 255) {}
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    uint8_t* p = &px_[(static_cast<size_t>(y) * w_ + x) * 3];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
  // Bresenham, `thick` pixels wide (a square pen).
  void line(int x0, int y0, int x1, int y1, Rgb c, int thick = 1) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
      for (int a = 0; a < thick; ++a)
        for (int b = 0; b < thick; ++b) set(x0 + a - thick / 2, y0 + b - thick / 2, c);
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }
  // Text with its top-left corner at (x, y); unknown characters are blank.
  void text(int x, int y, const std::string& s, Rgb c) {
    for (char ch : s) {
      bool own = false;  // capitals without a glyph of their own are drawn as small letters
      for (const Glyph& g : kFont) own = own || g.c == ch;
      const char want = own ? ch : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      for (const Glyph& g : kFont) {
        if (g.c != want) continue;
        for (size_t i = 0; i < 35; ++i) {
          if (g.rows[i] == '#') set(x + static_cast<int>(i % 5), y + static_cast<int>(i / 5), c);
        }
      }
      x += 6;
    }
  }
  static int text_width(const std::string& s) { return static_cast<int>(s.size()) * 6 - 1; }
  std::vector<uint8_t> take() { return std::move(px_); }

 private:
  int w_, h_;
  std::vector<uint8_t> px_;
};

// Round step for about `target` ticks over [lo, hi]: 1, 2 or 5 times 10^k.
double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

}  // namespace

std::string tick_label(double v) {
  char buf[32];
  const double a = std::fabs(v);
  if (v == 0) return "0";
  if (a >= 1e6)
    std::snprintf(buf, sizeof buf, "%gM", v / 1e6);
  else if (a >= 1e3)
    std::snprintf(buf, sizeof buf, "%gk", v / 1e3);
  else if (a >= 0.1)
    std::snprintf(buf, sizeof buf, "%g", v);
  else {
    const int e = static_cast<int>(std::floor(std::log10(a) + 1e-9));
    const double m = v / std::pow(10.0, e);
    if (std::fabs(m - std::round(m)) < 1e-6)
      std::snprintf(buf, sizeof buf, "%de%d", static_cast<int>(std::round(m)), e);
    else
      std::snprintf(buf, sizeof buf, "%.1fe%d", m, e);
  }
  return buf;
}

std::vector<uint8_t> render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  Canvas cv(o.width, o.height);
  const Rgb ink{40, 40, 40}, grid{225, 225, 225};
  const int left = 56, right = o.width - 16, top = 14, bottom = o.height - 34;

  // Data ranges over the drawable points.
  auto usable = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!o.log_y || y > 0);
  };
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const PlotSeries& s : series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      x_lo = std::min(x_lo, s.x[i]), x_hi = std::max(x_hi, s.x[i]);
      const double y = o.log_y ? std::log10(s.y[i]) : s.y[i];
      y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  }
  if (!(x_lo <= x_hi)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  if (x_hi == x_lo) x_hi = x_lo + 1;
  if (o.log_y) {
    y_lo = std::floor(y_lo), y_hi = std::ceil(y_hi);
    if (y_hi == y_lo) y_hi = y_lo + 1;
  } else {
    const double pad = y_hi > y_lo ? 0.05 * (y_hi - y_lo) : 1.0;
    y_lo -= pad, y_hi += pad;
  }
  auto px = [&](double x) {
    return left + static_cast<int>(std::lround((x - x_lo) / (x_hi - x_lo) * (right - left)));
  };
  auto py = [&](double y) {
    return bottom - static_cast<int>(std::lround((y - y_lo) / (y_hi - y_lo) * (bottom - top)));
  };

  // Grid and y ticks: decades (and 2x, 5x minor lines when few decades).
  if (o.log_y) {
    const int decades = static_cast<int>(y_hi - y_lo);
    for (int e = static_cast<int>(y_lo); e <= static_cast<int>(y_hi); ++e) {
      const int y = py(e);
      cv.line(left, y, right, y, grid);
      const std::string label = tick_label(std::pow(10.0, e));
      cv.text(left - 6 - Canvas::text_width(label), y - 3, label, ink);
      if (decades <= 3 && e < y_hi) {
        for (double m : {2.0, 5.0}) {
          const int ym = py(e + std::log10(m));
          for (int x = left; x <= right; x += 4) cv.set(x, ym, grid);
          // One decade alone would leave the axis with two numbers.
          if (decades == 1) {
            const std::string minor = tick_label(m * std::pow(10.0, e));
            cv.text(left - 6 - Canvas::text_width(minor), ym - 3, minor, ink);
          }
        }
      }
    }
  } else {
    const double step = nice_step(y_hi - y_lo, 5);
    for (double v = std::ceil(y_lo / step) * step; v <= y_hi; v += step) {
      const int y = py(v);
      cv.line(left, y, right, y, grid);
      const std::string label = tick_label(v);
      cv.text(left - 6 - Canvas::text_width(label), y - 3, label, ink);
    }
  }
  const double xs = nice_step(x_hi - x_lo, 6);
  for (double v = std::ceil(x_lo / xs) * xs; v <= x_hi + 1e-9; v += xs) {
    const int x = px(v);
    cv.line(x, bottom, x, bottom + 4, ink);
    const std::string label = tick_label(v);
    cv.text(x - Canvas::text_width(label) / 2, bottom + 8, label, ink);
  }
  cv.text((left + right) / 2 - Canvas::text_width(o.x_label) / 2, bottom + 20, o.x_label, ink);
  cv.line(left, top, left, bottom, ink);
  cv.line(left, bottom, right, bottom, ink);

  // Curves, then the legend on top.
  for (const PlotSeries& s : series) {
    bool have = false;
    int lx = 0, ly = 0;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      const int x = px(s.x[i]), y = py(o.log_y ? std::log10(s.y[i]) : s.y[i]);
      if (have)
        cv.line(lx, ly, x, y, s.colour, 2);
      else
        cv.line(x, y, x, y, s.colour, 3);
      have = true, lx = x, ly = y;
    }
  }
  int ly = top + 6;
  for (const PlotSeries& s : series) {
    const int lx = right - 8 - Canvas::text_width(s.name) - 22;
    cv.line(lx, ly + 3, lx + 16, ly + 3, s.colour, 2);
    cv.text(lx + 20, ly, s.name, ink);
    ly += 12;
  }
  return cv.take();
}

}  // namespace mofa

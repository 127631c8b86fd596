// The ground grid follows the view (it used to end 10 m from the origin),
// its lines fixed in the world and its axes through the origin only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/scene.h"

namespace mofa {
namespace {

void extent(const Scene& s, float* lo_x, float* hi_x) {
  *lo_x = 1e30f, *hi_x = -1e30f;
  for (const LineVertex& v : s.lines) *lo_x = std::min(*lo_x, v.position.x), *hi_x = std::max(*hi_x, v.position.x);
}

TEST(GroundGrid, CoversTheGroundAroundTheViewFarFromTheOrigin) {
  Scene far;
  add_ground_grid({5030.0f, 3010.0f}, 1000.0f, 50.0f, 2, &far);  // 50 m out along x, 30 m along z
  float lo = 0, hi = 0;
  extent(far, &lo, &hi);
  EXPECT_LE(lo, 4100.0f);
  EXPECT_GE(hi, 5900.0f);
  for (const LineVertex& v : far.lines) EXPECT_EQ(std::fmod(std::fabs(v.position.x), 50.0f), 0.0f);  // on the world's lines
  Scene home;
  add_ground_grid({0.0f, 0.0f}, 1000.0f, 50.0f, 2, &home);
  extent(home, &lo, &hi);
  EXPECT_EQ(lo, -1000.0f);
  EXPECT_EQ(hi, 1000.0f);
  EXPECT_EQ(far.lines.size(), home.lines.size());
  // The axes are coloured where they are, the origin's lines: not in the far grid.
  auto axis_lines = [](const Scene& s) {
    return std::count_if(s.lines.begin(), s.lines.end(), [](const LineVertex& v) { return v.color.r > 0.7f; });
  };
  EXPECT_EQ(axis_lines(home), 2);
  EXPECT_EQ(axis_lines(far), 0);
}

}  // namespace
}  // namespace mofa

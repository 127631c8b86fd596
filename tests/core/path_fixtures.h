// Paths the spline and the editor's path tests share.
#pragma once

#include <vector>

#include "model/generate_request.h"

namespace mofa::test {

constexpr float kPi = 3.14159265f;

// A straight walk along +X, 0 -> 200 cm over 40 frames, points every 10.
inline std::vector<PathPoint> straight_x() {
  std::vector<PathPoint> c(5);
  for (int i = 0; i < 5; ++i) c[i].frame = 10 * i, c[i].x = 50.0f * i;
  return c;
}

}  // namespace mofa::test

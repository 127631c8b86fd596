#include "model/path_fit.h"

#include <algorithm>
#include <cmath>

#include "clip/heading.h"
#include "clip/representation.h"

namespace mofa {

bool PathTarget::any() const {
  return std::any_of(mask.begin(), mask.end(), [](float m) { return m != 0.0f; });
}

void fit_root_to_path(float* rows, int T, int C, int off, const PathTarget& target, float sigma, float corridor) {
  if (T < 1 || target.frames != T || !(sigma > 0.0f)) return;
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0f * sigma)));
  std::vector<float> kernel(2 * radius + 1);
  for (int i = -radius; i <= radius; ++i) kernel[i + radius] = std::exp(-0.5f * i * i / (sigma * sigma));
  // The weight a frame with every neighbour given would have: a frame is
  // moved by its gap's blend times its share of that, so a lone waypoint
  // pulls its neighbourhood only part of the way.
  float full = 0.0f;
  for (float k : kernel) full += k;
  std::vector<float> gap(T), have(T), shift(T);
  for (int ch = 0; ch < 3; ++ch) {
    for (int f = 0; f < T; ++f) {
      const float m = target.mask[static_cast<size_t>(f) * 3 + ch];
      have[f] = m != 0.0f ? 1.0f : 0.0f;
      gap[f] = 0.0f;
      if (m == 0.0f) continue;
      const float* r = rows + static_cast<size_t>(f) * C + off;
      const float want = target.value[static_cast<size_t>(f) * 3 + ch];
      gap[f] = ch == 0   ? want - r[kTrajRootX]
               : ch == 1 ? want - r[kTrajRootZ]
                         : wrap_angle(want - std::atan2(r[kTrajHeadingSin], r[kTrajHeadingCos]));
    }
    for (int f = 0; f < T; ++f) {
      float sum = 0.0f, weight = 0.0f;
      for (int i = std::max(0, f - radius); i <= std::min(T - 1, f + radius); ++i) {
        const float k = kernel[i - f + radius] * have[i];
        sum += k * gap[i];
        weight += k;
      }
      shift[f] = weight > 0.0f ? sum / weight * std::min(1.0f, weight / (0.5f * full)) : 0.0f;
    }
    for (int f = 0; f < T; ++f) {
      float* r = rows + static_cast<size_t>(f) * C + off;
      if (ch == 0) {
        r[kTrajRootX] += shift[f];
      } else if (ch == 1) {
        r[kTrajRootZ] += shift[f];
      } else {
        const float c = std::cos(shift[f]), s = std::sin(shift[f]), x = r[kTrajHeadingCos],
                    y = r[kTrajHeadingSin];
        r[kTrajHeadingCos] = c * x - s * y;
        r[kTrajHeadingSin] = s * x + c * y;
      }
    }
  }
  if (!(corridor > 0.0f)) return;
  for (int f = 0; f < T; ++f) {
    const float* m = &target.mask[static_cast<size_t>(f) * 3];
    if (m[0] == 0.0f || m[1] == 0.0f) continue;
    float* r = rows + static_cast<size_t>(f) * C + off;
    const float* v = &target.value[static_cast<size_t>(f) * 3];
    const float dx = r[kTrajRootX] - v[0], dz = r[kTrajRootZ] - v[1], d = std::sqrt(dx * dx + dz * dz);
    if (d < 1e-6f) continue;
    const float k = corridor * std::tanh(d / corridor) / d;
    r[kTrajRootX] = v[0] + dx * k;
    r[kTrajRootZ] = v[1] + dz * k;
  }
}

}  // namespace mofa

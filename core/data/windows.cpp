#include "data/windows.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mofa {

FeatureStats window_feature_stats(const std::vector<const Clip*>& clips, int frames, int stride) {
  assert(frames > 0 && stride > 0);
  std::vector<double> sum, sum_sq;
  double count = 0;
  for (const Clip* clip : clips) {
    if (clip->num_frames == 0) continue;
    const int length = std::min(frames, clip->num_frames);
    for (int start = 0; start + length <= clip->num_frames; start += stride) {
      const std::vector<float> f = window_features(*clip, start, length);
      const size_t width = f.size() / length;
      if (sum.empty()) sum.assign(width, 0.0), sum_sq.assign(width, 0.0);
      assert(width == sum.size());  // one skeleton per statistics set
      for (size_t i = 0; i < f.size(); ++i) {
        sum[i % width] += f[i];
        sum_sq[i % width] += double(f[i]) * f[i];
      }
      count += length;
    }
  }
  FeatureStats stats;
  for (size_t c = 0; c < sum.size(); ++c) {
    const double mean = sum[c] / count;
    const double var = std::max(0.0, sum_sq[c] / count - mean * mean);
    stats.mean.push_back(static_cast<float>(mean));
    stats.std.push_back(std::max(kMinFeatureStd, static_cast<float>(std::sqrt(var))));
  }
  return stats;
}

}  // namespace mofa

#include "model/long_windows.h"

#include <algorithm>

namespace mofa {

std::vector<int> window_starts(int frames, int window, int stride) {
  if (frames <= window) return {0};
  std::vector<int> starts;
  for (int s = 0; s + window < frames; s += stride) starts.push_back(s);
  starts.push_back(frames - window);
  return starts;
}

std::vector<int> window_seams(int frames, int window, int stride) {
  std::vector<int> seams;
  for (int s : window_starts(frames, window, stride)) {
    if (s > 0) seams.push_back(s);
    if (s + window - 1 < frames - 1) seams.push_back(s + window - 1);
  }
  std::sort(seams.begin(), seams.end());
  seams.erase(std::unique(seams.begin(), seams.end()), seams.end());
  return seams;
}

float window_weight(int i, int window) {
  const int edge = std::min(i, window - 1 - i);  // frames to the nearer edge
  return (edge + 1.0f) / ((window + 1) / 2);
}

}  // namespace mofa

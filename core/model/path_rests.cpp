#include "model/path_rests.h"

#include <algorithm>
#include <cmath>

#include "model/stand.h"

namespace mofa {

std::vector<FrameSpan> path_rests(const std::vector<PathPoint>& path) {
  std::vector<PathPoint> p = path;
  std::sort(p.begin(), p.end(), [](const PathPoint& a, const PathPoint& b) { return a.frame < b.frame; });
  std::vector<FrameSpan> out;
  for (size_t a = 0; a < p.size();) {
    size_t b = a;
    while (b + 1 < p.size() && p[b + 1].frame == p[b].frame + 1 &&
           std::hypot(p[b + 1].x - p[a].x, p[b + 1].z - p[a].z) <= kRestCm)
      ++b;
    if (p[b].frame - p[a].frame + 1 >= kRestFrames) out.push_back({p[a].frame, p[b].frame});
    a = b + 1;
  }
  return out;
}

bool lock_request_feet(const Clip& clip, const std::vector<float>& contact_prob,
                       const std::vector<Keyframe>& keys, const std::vector<PathPoint>& path, bool exact_path,
                       Clip* out, std::string* error) {
  const std::vector<FrameSpan> standing =
      exact_path ? stand_spans(path, leg_key_frames(keys, clip.skeleton)) : std::vector<FrameSpan>();
  return lock_generated_feet(clip, contact_prob, out, error, key_frames(keys), path_rests(path), standing);
}

}  // namespace mofa

#include "eval/clip_metrics.h"

#include <algorithm>
#include <cmath>

#include "eval/metrics.h"

namespace mofa {

ClipMetrics measure_clip(const Clip& clip, const std::vector<Keyframe>& keys,
                         const std::vector<PathPoint>& path) {
  ClipMetrics m;
  const Positions p(clip);
  m.slide_per_frame = foot_slide_per_frame(p);
  m.accel_per_frame = acceleration_per_frame(p);
  m.fs_cm = foot_sliding_cm(p);
  m.stance = stance_share(p);
  for (char on : mofa::stance_per_frame(p)) m.stance_per_frame.push_back(on);
  m.js = joint_smoothness(p);
  m.mf = motion_fluency(p);

  // K-MPJPE against each key's pose at its frame.
  double key_sum = 0.0;
  for (const Keyframe& k : keys) {
    if (k.frame < 0 || k.frame >= clip.num_frames ||
        k.local_rotations.size() != static_cast<size_t>(clip.num_joints()))
      continue;
    const Vec3& root = clip.root_positions[k.frame];
    key_sum += pose_error_cm(clip.skeleton, clip.frame_rotations(k.frame), root, k.local_rotations.data(),
                             k.has_root ? k.root_position : root, !k.has_root);
    ++m.keys;
  }
  m.kmpjpe_cm = m.keys > 0 ? key_sum / m.keys : 0.0;

  m.path_per_frame.assign(std::max(clip.num_frames, 0), 0.0);
  for (const PathPoint& pp : path) {
    if (pp.frame < 0 || pp.frame >= clip.num_frames) continue;
    const Vec3& r = clip.root_positions[pp.frame];
    const double d = std::hypot(r.x - pp.x, r.z - pp.z);
    m.path_per_frame[pp.frame] = d;
    m.path_mean_cm += d;
    m.path_max_cm = std::max(m.path_max_cm, d);
    ++m.path_points;
  }
  if (m.path_points > 0) m.path_mean_cm /= m.path_points;
  return m;
}

}  // namespace mofa

// resample(): the time grid of clip_ops.h, SLERP/LERP between the two source
// frames around each output time.
#include <algorithm>
#include <cassert>
#include <cmath>

#include "clip/clip_ops.h"

namespace mofa {

void sample_pose(const Clip& clip, double frame, Quat* rotations, Vec3* root) {
  const int n = clip.num_frames, joints = clip.num_joints();
  const double s = std::clamp(frame, 0.0, static_cast<double>(n - 1));
  const int a = std::min(static_cast<int>(std::floor(s)), n - 1);
  const int b = std::min(a + 1, n - 1);
  const float t = static_cast<float>(s - a);
  const Quat* ra = clip.frame_rotations(a);
  const Quat* rb = clip.frame_rotations(b);
  if (t == 0.0f) {
    // On a source frame: copy, so same-rate resampling is exact.
    for (int j = 0; j < joints; ++j) rotations[j] = ra[j];
    *root = clip.root_positions[a];
    return;
  }
  for (int j = 0; j < joints; ++j) rotations[j] = slerp(ra[j], rb[j], t);
  *root = clip.root_positions[a] * (1.0f - t) + clip.root_positions[b] * t;
}

Clip resample(const Clip& clip, float fps) {
  assert(fps > 0.0f && clip.fps > 0.0f);
  Clip out;
  out.skeleton = clip.skeleton;
  out.fps = fps;
  const int joints = clip.num_joints();
  const int n = clip.num_frames;
  if (n <= 0 || !(fps > 0.0f)) return out;
  // In double, with a thousandth of a frame of slack: BVH frame times are
  // rounded (0.0333333 s reads as 30.00003 fps), and 31 frames at that rate
  // should still give 21 at 20 fps, not lose the last to a microsecond.
  const double ratio = static_cast<double>(clip.fps) / fps;  // source frames per output frame
  const int m = static_cast<int>(std::floor((n - 1) / ratio + 1e-3)) + 1;
  out.num_frames = m;
  out.rotations.resize(static_cast<size_t>(m) * joints);
  out.root_positions.resize(m);
  for (int i = 0; i < m; ++i) sample_pose(clip, i * ratio, out.frame_rotations(i), &out.root_positions[i]);
  return out;
}

}  // namespace mofa

#include "clip/window.h"

#include <cassert>

#include "clip/clip_ops.h"
#include "clip/representation.h"

namespace mofa {

Clip window_clip(const Clip& clip, int start, int frames) {
  assert(start >= 0 && frames > 0 && start + frames <= clip.num_frames);
  const size_t joints = static_cast<size_t>(clip.num_joints());
  Clip w;
  w.skeleton = clip.skeleton;
  w.fps = clip.fps;
  w.num_frames = frames;
  w.rotations.assign(clip.rotations.begin() + start * joints, clip.rotations.begin() + (start + frames) * joints);
  w.root_positions.assign(clip.root_positions.begin() + start, clip.root_positions.begin() + start + frames);
  canonicalize(&w);
  return w;
}

std::vector<float> window_features(const Clip& clip, int start, int frames) {
  return motion_features(window_clip(clip, start, frames));
}

}  // namespace mofa

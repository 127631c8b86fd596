#include "eval/interp.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "clip/heading.h"
#include "clip/window.h"

namespace mofa {
namespace {

// Piecewise-linear track through (frame, value) points, held at both ends;
// `angle` interpolates the shorter way round.
struct Track {
  std::map<int, float> points;
  bool angle = false;
  bool empty() const { return points.empty(); }
  float at(int frame) const {
    auto hi = points.lower_bound(frame);
    if (hi == points.end()) return std::prev(hi)->second;
    if (hi->first == frame || hi == points.begin()) return hi->second;
    auto lo = std::prev(hi);
    const float t = static_cast<float>(frame - lo->first) / static_cast<float>(hi->first - lo->first);
    const float d = angle ? wrap_angle(hi->second - lo->second) : hi->second - lo->second;
    return lo->second + t * d;
  }
};

}  // namespace

Clip interpolate_request(const Skeleton& skeleton, const GenerateRequest& request) {
  const int joints = skeleton.num_joints();
  const int frames = request.frames;
  const HeadingAxis axis = heading_axis(skeleton);
  Clip clip;
  clip.skeleton = skeleton;
  clip.fps = kModelFps;
  clip.num_frames = frames;
  clip.rotations.assign(static_cast<size_t>(frames) * joints, Quat(1, 0, 0, 0));
  clip.root_positions.assign(frames,
                             Vec3(0.0f, skeleton.offsets.empty() ? 0.0f : skeleton.offsets[0].y, 0.0f));

  std::vector<const Keyframe*> keys;
  for (const Keyframe& k : request.keyframes) keys.push_back(&k);
  std::sort(keys.begin(), keys.end(),
            [](const Keyframe* a, const Keyframe* b) { return a->frame < b->frame; });

  Track x, y, z, heading;
  heading.angle = true;
  for (const PathPoint& p : request.path) {
    x.points[p.frame] = p.x;
    z.points[p.frame] = p.z;
    if (p.has_height) y.points[p.frame] = p.y;
    if (p.has_heading) heading.points[p.frame] = p.heading;
  }
  for (const Keyframe* k : keys) {  // a keyframe's root wins (as in the model's conditions)
    if (!k->has_root) continue;
    x.points[k->frame] = k->root_position.x;
    y.points[k->frame] = k->root_position.y;
    z.points[k->frame] = k->root_position.z;
    std::vector<Quat> r = k->local_rotations;
    for (Quat& q : r) q = glm::normalize(q);
    heading.points[k->frame] = heading_of(skeleton, axis, r.data());
  }
  if (y.empty()) {
    for (const Keyframe* k : keys) y.points[k->frame] = k->root_position.y;
  }

  for (int f = 0; f < frames; ++f) {
    Quat* out = clip.frame_rotations(f);
    if (!keys.empty()) {
      auto after = std::lower_bound(keys.begin(), keys.end(), f,
                                    [](const Keyframe* k, int frame) { return k->frame < frame; });
      const Keyframe *a, *b;  // the keys around f (one key: held)
      if (after == keys.end()) {
        a = b = keys.back();
      } else if ((*after)->frame == f || after == keys.begin()) {
        a = b = *after;
      } else {
        a = *std::prev(after), b = *after;
      }
      const float t = b->frame > a->frame ? static_cast<float>(f - a->frame) / (b->frame - a->frame) : 0.0f;
      for (int j = 0; j < joints; ++j) {
        out[j] = slerp(glm::normalize(a->local_rotations[j]), glm::normalize(b->local_rotations[j]), t);
      }
    }
    if (!heading.empty()) {
      const float now = heading_of(skeleton, axis, out);
      out[0] = glm::normalize(quat_from_yaw(wrap_angle(heading.at(f) - now)) * out[0]);
    }
    Vec3& root = clip.root_positions[f];
    if (!x.empty()) root.x = x.at(f), root.z = z.at(f);
    if (!y.empty()) root.y = y.at(f);
  }
  return clip;
}

}  // namespace mofa

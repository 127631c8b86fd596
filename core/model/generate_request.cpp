#include "model/generate_request.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "clip/heading.h"

namespace mofa {

bool known_sampler(const std::string& name) {
  for (const char* n : kSamplerNames)
    if (name == n) return true;
  return false;
}

std::string path_point_too_far(const PathPoint& p) {
  for (const auto& [name, v] :
       {std::pair<const char*, float>{"x", p.x}, {"y", p.has_height ? p.y : 0.0f}, {"z", p.z}}) {
    if (std::fabs(v) > kMaxPathCoordinateCm) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", v);
      return std::string(name) + ": " + value + " cm is more than 10 km from the origin";
    }
  }
  return "";
}

bool operator==(const Keyframe& a, const Keyframe& b) {
  return a.frame == b.frame && a.local_rotations == b.local_rotations && a.has_root == b.has_root &&
         a.root_position == b.root_position && a.joints == b.joints;
}

bool operator==(const PathPoint& a, const PathPoint& b) {
  return a.frame == b.frame && a.x == b.x && a.z == b.z && a.has_height == b.has_height && a.y == b.y &&
         a.has_heading == b.has_heading && a.heading == b.heading;
}
std::vector<int> key_frames(const std::vector<Keyframe>& keys) {
  std::vector<int> out;
  for (const Keyframe& k : keys) out.push_back(k.frame);
  return out;
}

std::vector<int> evenly_spread_frames(int frames, int count) {
  std::vector<int> out;
  if (count <= 0 || frames <= 0) return out;
  if (count == 1) return {(frames - 1) / 2};
  // Steps of (frames - 1) / (count - 1) >= 1 when count <= frames, so the
  // rounded frames are distinct.
  for (int i = 0; i < count; ++i) {
    out.push_back(static_cast<int>(std::lround(static_cast<double>(i) * (frames - 1) / (count - 1))));
  }
  return out;
}

Keyframe keyframe_from_clip(const Clip& clip, int frame) {
  Keyframe k;
  k.frame = frame;
  k.local_rotations.assign(clip.frame_rotations(frame), clip.frame_rotations(frame) + clip.num_joints());
  k.root_position = clip.root_positions[frame];
  return k;
}

GenerateRequest request_from_clip(const Clip& clip, int keys) {
  GenerateRequest r;
  r.frames = clip.num_frames;
  const std::vector<float> headings = clip_headings(clip);
  for (int f = 0; f < clip.num_frames; ++f) {
    const Vec3& p = clip.root_positions[f];
    PathPoint point;
    point.frame = f;
    point.x = p.x;
    point.z = p.z;
    point.has_height = true;
    point.y = p.y;
    point.has_heading = true;
    point.heading = headings[f];
    r.path.push_back(point);
  }
  for (int f : evenly_spread_frames(clip.num_frames, std::min(keys, clip.num_frames)))
    r.keyframes.push_back(keyframe_from_clip(clip, f));
  return r;
}

}  // namespace mofa

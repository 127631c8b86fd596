#include "model/generate_request.h"

#include <cmath>
#include <set>

#include "clip/heading.h"
#include "diffusion/sampler.h"

namespace mofa {

bool operator==(const Keyframe& a, const Keyframe& b) {
  return a.frame == b.frame && a.local_rotations == b.local_rotations && a.has_root == b.has_root &&
         a.root_position == b.root_position;
}

bool operator==(const PathPoint& a, const PathPoint& b) {
  return a.frame == b.frame && a.x == b.x && a.z == b.z && a.has_height == b.has_height && a.y == b.y &&
         a.has_heading == b.has_heading && a.heading == b.heading;
}
namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

std::string range(int lo, int hi_exclusive) {
  return "[" + std::to_string(lo) + ", " + std::to_string(hi_exclusive) + ")";
}

bool finite3(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// make_sampler is the one list of names.
bool known_sampler(const std::string& name) { return make_sampler(name, Schedule(2)) != nullptr; }

}  // namespace

bool validate_generate_request(const GenerateRequest& r, const Skeleton& skeleton, int max_frames,
                               std::string* error) {
  if (r.frames < 1 || r.frames > max_frames) {
    return fail(error, "frames: " + std::to_string(r.frames) + " out of range [1, " +
                           std::to_string(max_frames) + "]");
  }
  if (r.steps < 1 || r.steps > kMaxSamplerSteps) {
    return fail(error, "steps: " + std::to_string(r.steps) + " out of range [1, " +
                           std::to_string(kMaxSamplerSteps) + "]");
  }
  if (!(r.blend_seconds >= 0.0f && r.blend_seconds <= 2.0f)) {
    return fail(error, "blend_seconds: " + std::to_string(r.blend_seconds) + " out of range [0, 2]");
  }
  if (r.candidates < 1 || r.candidates > kMaxCandidates) {
    return fail(error, "candidates: " + std::to_string(r.candidates) + " out of range [1, " +
                           std::to_string(kMaxCandidates) + "]");
  }
  if (!known_sampler(r.sampler)) {
    return fail(error, "sampler: unknown name '" + r.sampler + "' (dpmpp, ddim, ddpm)");
  }
  const size_t joints = static_cast<size_t>(skeleton.num_joints());
  std::set<int> seen;
  for (size_t i = 0; i < r.keyframes.size(); ++i) {
    const Keyframe& k = r.keyframes[i];
    const std::string field = "keyframes[" + std::to_string(i) + "]";
    if (k.frame < 0 || k.frame >= r.frames) {
      return fail(error,
                  field + ".frame: " + std::to_string(k.frame) + " out of range " + range(0, r.frames));
    }
    if (!seen.insert(k.frame).second) {
      return fail(error, field + ".frame: a second keyframe at frame " + std::to_string(k.frame));
    }
    if (k.local_rotations.size() != joints) {
      return fail(error, field + ".local_rotations: " + std::to_string(k.local_rotations.size()) +
                             " rotations, the model's skeleton has " + std::to_string(joints) + " joints");
    }
    for (size_t j = 0; j < joints; ++j) {
      const Quat& q = k.local_rotations[j];
      const float n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
      if (!std::isfinite(n) || !(n > 1e-12f)) {
        return fail(error, field + ".local_rotations[" + std::to_string(j) + "] (" + skeleton.names[j] +
                               "): not a finite non-zero quaternion");
      }
    }
    if (k.has_root && !finite3(k.root_position)) return fail(error, field + ".root_position: not finite");
  }
  seen.clear();
  for (size_t i = 0; i < r.path.size(); ++i) {
    const PathPoint& p = r.path[i];
    const std::string field = "path[" + std::to_string(i) + "]";
    if (p.frame < 0 || p.frame >= r.frames) {
      return fail(error,
                  field + ".frame: " + std::to_string(p.frame) + " out of range " + range(0, r.frames));
    }
    if (!seen.insert(p.frame).second) {
      return fail(error, field + ".frame: a second path point at frame " + std::to_string(p.frame));
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.z)) return fail(error, field + ": x and z must be finite");
    if (p.has_height && !std::isfinite(p.y)) return fail(error, field + ".y: not finite");
    if (p.has_heading && !std::isfinite(p.heading)) return fail(error, field + ".heading: not finite");
  }
  return true;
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

// validate_generate_request: every rule a request must keep before a model
// samples it (the sampler names are generate_request.h's kSamplerNames).
#include <cmath>
#include <set>

#include "clip/heading.h"
#include "model/generate_request.h"

namespace mofa {

namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

std::string range(int lo, int hi_exclusive) {
  return "[" + std::to_string(lo) + ", " + std::to_string(hi_exclusive) + ")";
}

bool finite3(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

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
  if (!(r.path_guidance >= 0.0f && r.path_guidance <= kMaxPathGuidance)) {
    return fail(error, "path_guidance: " + std::to_string(r.path_guidance) + " out of range [0, " +
                           std::to_string(kMaxPathGuidance) + "]");
  }
  if (!(r.path_fit_seconds >= 0.0f && r.path_fit_seconds <= kMaxPathFitSeconds)) {
    return fail(error, "path_fit_seconds: " + std::to_string(r.path_fit_seconds) + " out of range [0, " +
                           std::to_string(kMaxPathFitSeconds) + "]");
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
    for (size_t i = 0; i < k.joints.size(); ++i) {
      if (k.joints[i] < 0 || k.joints[i] >= static_cast<int>(joints) || (i > 0 && k.joints[i] <= k.joints[i - 1]))
        return fail(error, field + ".joints: expected distinct joints of the skeleton in order");
    }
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
    if (const std::string far = path_point_too_far(p); !far.empty()) return fail(error, field + "." + far);
  }
  return true;
}

}  // namespace mofa

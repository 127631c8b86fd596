#include "clip/clip.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace mofa {
namespace {

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

void set_why(std::string* why, const std::string& text) {
  if (why) *why = text;
}

}  // namespace

bool Clip::valid(std::string* why) const {
  if (!skeleton.valid(why)) return false;
  if (!(std::isfinite(fps) && fps > 0.0f)) {
    set_why(why, "fps must be finite and > 0, got " + std::to_string(fps));
    return false;
  }
  if (num_frames < 0) {
    set_why(why, "negative num_frames " + std::to_string(num_frames));
    return false;
  }
  const size_t frames = static_cast<size_t>(num_frames);
  const size_t joints = static_cast<size_t>(num_joints());
  if (rotations.size() != frames * joints) {
    set_why(why, "rotations has " + std::to_string(rotations.size()) + " entries, expected " +
                     std::to_string(frames) + " frames x " + std::to_string(joints) + " joints");
    return false;
  }
  if (root_positions.size() != frames) {
    set_why(why, "root_positions has " + std::to_string(root_positions.size()) +
                     " entries, expected " + std::to_string(frames));
    return false;
  }
  for (int j = 0; j < num_joints(); ++j) {
    if (!finite(skeleton.offsets[j]) || !finite(skeleton.end_sites[j])) {
      set_why(why, "joint " + std::to_string(j) + " (" + skeleton.names[j] +
                       ") has a non-finite offset or end site");
      return false;
    }
  }
  for (size_t i = 0; i < rotations.size(); ++i) {
    const Quat& q = rotations[i];
    // A zero quaternion (e.g. from std::vector<Quat>(n): GLM's default
    // constructor does not set identity) is finite but not a rotation.
    const float norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!finite(q) || std::abs(norm - 1.0f) > 1e-3f) {
      set_why(why, "rotation of frame " + std::to_string(i / joints) + ", joint " +
                       std::to_string(i % joints) + " is not a finite unit quaternion");
      return false;
    }
  }
  for (size_t f = 0; f < frames; ++f) {
    if (!finite(root_positions[f])) {
      set_why(why, "root position of frame " + std::to_string(f) + " is not finite");
      return false;
    }
  }
  return true;
}

std::vector<Vec3> clip_joint_positions(const Clip& clip) {
  const int joints = clip.num_joints();
  const size_t frames = static_cast<size_t>(std::max(clip.num_frames, 0));
  assert(clip.rotations.size() == frames * joints && clip.root_positions.size() == frames);
  if (clip.rotations.size() != frames * joints || clip.root_positions.size() != frames) return {};
  std::vector<Vec3> positions(frames * joints);
  for (size_t f = 0; f < frames; ++f) {
    forward_kinematics(clip.skeleton, clip.frame_rotations(static_cast<int>(f)),
                       clip.root_positions[f], positions.data() + f * joints, nullptr);
  }
  return positions;
}

}  // namespace mofa

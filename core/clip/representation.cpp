#include "clip/representation.h"

#include <cmath>

namespace mofa {
namespace {

bool finite_row(const float* row, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(row[i])) return false;
  }
  return true;
}

// mat3_from_rot6 picks some rotation for degenerate input; the decoder
// refuses it instead, so garbage is reported rather than posed.
bool rot6_independent(const float* r) {
  const Vec3 a(r[0], r[1], r[2]), b(r[3], r[4], r[5]);
  const float na = glm::length(a), nb = glm::length(b);
  if (!(na > 1e-6f) || !(nb > 1e-6f)) return false;
  return glm::length(glm::cross(a, b)) > 1e-6f * na * nb;
}

void write_rot6(const Rot6& r, float* dst) {
  for (int k = 0; k < kRot6Size; ++k) dst[k] = r[k];
}

// yaw(radians) * q in double, rounded once: the root goes through one more
// product than other joints, and the round trip is held to 1e-4 cm.
glm::dquat yawed(double radians, const Quat& q) {
  const glm::dquat yaw(std::cos(0.5 * radians), 0.0, std::sin(0.5 * radians), 0.0);
  return glm::normalize(yaw * glm::dquat(q.w, q.x, q.y, q.z));
}

// The root's m1 block: quat_from_yaw(-heading) * R_root as 6D.
Rot6 root_rot6(float heading, const Quat& root) {
  const glm::dmat3 m = glm::mat3_cast(yawed(-static_cast<double>(heading), root));
  return rot6_from_mat3(Mat3(m));
}

}  // namespace

std::vector<float> heading_rates(const std::vector<float>& h, float fps) {
  const size_t n = h.size();
  std::vector<float> rate(n, 0.0f);
  if (n < 2) return rate;
  // Each step wrapped on its own, so a turn through +-pi reads as the small
  // step it is, not as a jump of 2 pi.
  auto step = [&](size_t i) { return wrap_angle(h[i + 1] - h[i]); };
  rate[0] = step(0) * fps;
  rate[n - 1] = step(n - 2) * fps;
  for (size_t i = 1; i + 1 < n; ++i) rate[i] = (step(i - 1) + step(i)) * 0.5f * fps;
  return rate;
}

std::vector<float> trajectory_features(const Clip& clip) {
  const int frames = std::max(clip.num_frames, 0);
  const std::vector<float> h = clip_headings(clip);
  const std::vector<float> rate = heading_rates(h, clip.fps);
  std::vector<float> t(static_cast<size_t>(frames) * kTrajectorySize);
  for (int f = 0; f < frames; ++f) {
    float* row = t.data() + static_cast<size_t>(f) * kTrajectorySize;
    const Vec3& p = clip.root_positions[f];
    row[kTrajRootX] = p.x;
    row[kTrajRootY] = p.y;
    row[kTrajRootZ] = p.z;
    row[kTrajHeadingCos] = std::cos(h[f]);
    row[kTrajHeadingSin] = std::sin(h[f]);
    row[kTrajHeadingRate] = rate[f];
  }
  return t;
}

std::vector<float> motion_features(const Clip& clip) {
  const int joints = clip.num_joints();
  const int frames = std::max(clip.num_frames, 0);
  const int width = motion_feature_size(joints);
  const std::vector<float> h = clip_headings(clip);
  const std::vector<float> t = trajectory_features(clip);
  std::vector<float> out(static_cast<size_t>(frames) * width);
  for (int f = 0; f < frames; ++f) {
    float* row = out.data() + static_cast<size_t>(f) * width;
    const Quat* q = clip.frame_rotations(f);
    write_rot6(root_rot6(h[f], q[0]), row);
    for (int j = 1; j < joints; ++j) write_rot6(rot6_from_quat(q[j]), row + j * kRot6Size);
    std::copy(t.begin() + static_cast<size_t>(f) * kTrajectorySize,
              t.begin() + static_cast<size_t>(f + 1) * kTrajectorySize, row + trajectory_offset(joints));
  }
  return out;
}

bool clip_from_features(const Skeleton& skeleton, float fps, const float* features, int frames, Clip* out) {
  const int joints = skeleton.num_joints();
  const int width = motion_feature_size(joints);
  if (frames < 0 || (frames > 0 && !features) || !(fps > 0.0f) || joints == 0) return false;
  Clip clip;
  clip.skeleton = skeleton;
  clip.fps = fps;
  clip.num_frames = frames;
  clip.rotations.resize(static_cast<size_t>(frames) * joints);
  clip.root_positions.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const float* row = features + static_cast<size_t>(f) * width;
    if (!finite_row(row, width)) return false;
    const float* traj = row + trajectory_offset(joints);
    const float c = traj[kTrajHeadingCos], s = traj[kTrajHeadingSin];
    if (!(c * c + s * s > 1e-12f)) return false;
    Quat* q = clip.frame_rotations(f);
    for (int j = 0; j < joints; ++j) {
      const float* r = row + j * kRot6Size;
      if (!rot6_independent(r)) return false;
      q[j] = quat_from_rot6(Rot6{r[0], r[1], r[2], r[3], r[4], r[5]});
    }
    const glm::dquat root = yawed(std::atan2(static_cast<double>(s), static_cast<double>(c)), q[0]);
    q[0] = Quat(static_cast<float>(root.w), static_cast<float>(root.x), static_cast<float>(root.y),
                static_cast<float>(root.z));
    clip.root_positions[f] = Vec3(traj[kTrajRootX], traj[kTrajRootY], traj[kTrajRootZ]);
  }
  *out = std::move(clip);
  return true;
}

std::vector<GroundPoint> ground_path(const Clip& clip) {
  const std::vector<float> h = clip_headings(clip);
  std::vector<GroundPoint> path(h.size());
  for (size_t f = 0; f < h.size(); ++f) path[f] = {clip.root_positions[f].x, clip.root_positions[f].z, h[f]};
  return path;
}

std::vector<GroundPoint> ground_path(const float* features, int frames, int joints) {
  std::vector<GroundPoint> path(static_cast<size_t>(std::max(frames, 0)));
  const int width = motion_feature_size(joints);
  for (int f = 0; f < frames; ++f) {
    const float* t = features + static_cast<size_t>(f) * width + trajectory_offset(joints);
    path[f] = {t[kTrajRootX], t[kTrajRootZ], std::atan2(t[kTrajHeadingSin], t[kTrajHeadingCos])};
  }
  return path;
}

}  // namespace mofa

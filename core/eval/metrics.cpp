#include "eval/metrics.h"

#include <algorithm>
#include <cmath>

#include "clip/contacts.h"
#include "clip/heading.h"

namespace mofa {
namespace {

double distance(const Vec3& a, const Vec3& b) { return glm::length(glm::dvec3(a) - glm::dvec3(b)); }

// Joint positions of a pose, in its root's frame (root at the origin,
// heading turned to 0) when `align`.
std::vector<Vec3> pose_positions(const Skeleton& skeleton, const Quat* local, const Vec3& root, bool align) {
  const int joints = skeleton.num_joints();
  std::vector<Vec3> out(joints);
  if (!align) {
    forward_kinematics(skeleton, local, root, out.data(), nullptr);
    return out;
  }
  std::vector<Quat> rotations(local, local + joints);
  const float heading = heading_of(skeleton, heading_axis(skeleton), rotations.data());
  rotations[0] = quat_from_yaw(-heading) * rotations[0];
  forward_kinematics(skeleton, rotations.data(), Vec3(0.0f), out.data(), nullptr);
  return out;
}

}  // namespace

Positions::Positions(const Clip& clip)
    : frames(clip.num_frames), joints(clip.num_joints()), fps(clip.fps), p(clip_joint_positions(clip)) {
  FootContacts contacts;
  if (foot_contacts(clip, ContactParams{}, &contacts, nullptr)) {
    feet = contacts.left_joints;
    left_feet = static_cast<int>(feet.size());
    feet.insert(feet.end(), contacts.right_joints.begin(), contacts.right_joints.end());
    floor_cm = contacts.floor_cm;
  }
}

double mpjpe_cm(const Positions& a, const Positions& b) {
  if (a.p.empty() || a.p.size() != b.p.size()) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < a.p.size(); ++i) sum += distance(a.p[i], b.p[i]);
  return sum / static_cast<double>(a.p.size());
}

double pose_error_cm(const Skeleton& skeleton, const Quat* a, const Vec3& a_root, const Quat* b,
                     const Vec3& b_root, bool align) {
  const std::vector<Vec3> pa = pose_positions(skeleton, a, a_root, align);
  const std::vector<Vec3> pb = pose_positions(skeleton, b, b_root, align);
  double sum = 0.0;
  for (size_t j = 0; j < pa.size(); ++j) sum += distance(pa[j], pb[j]);
  return pa.empty() ? 0.0 : sum / static_cast<double>(pa.size());
}

double kmpjpe_cm(const Clip& a, const Clip& b, const std::vector<int>& frames, bool align) {
  if (frames.empty()) return 0.0;
  double sum = 0.0;
  for (int f : frames) {
    sum += pose_error_cm(a.skeleton, a.frame_rotations(f), a.root_positions[f], b.frame_rotations(f),
                         b.root_positions[f], align);
  }
  return sum / static_cast<double>(frames.size());
}

double path_error_cm(const Clip& a, const std::vector<PathPoint>& path) {
  double sum = 0.0;
  int n = 0;
  for (const PathPoint& q : path) {
    if (q.frame < 0 || q.frame >= a.num_frames) continue;
    sum += std::hypot(a.root_positions[q.frame].x - q.x, a.root_positions[q.frame].z - q.z);
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

double trajectory_error_cm(const Clip& a, const Clip& reference, bool ground) {
  const int frames = std::min(a.num_frames, reference.num_frames);
  if (frames <= 0) return 0.0;
  double sum = 0.0;
  for (int f = 0; f < frames; ++f) {
    glm::dvec3 d = glm::dvec3(a.root_positions[f]) - glm::dvec3(reference.root_positions[f]);
    if (ground) d.y = 0.0;
    sum += glm::length(d);
  }
  return sum / frames;
}

double diversity_cm(const std::vector<Positions>& samples) {
  double sum = 0.0;
  int pairs = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    for (size_t k = i + 1; k < samples.size(); ++k) sum += mpjpe_cm(samples[i], samples[k]), ++pairs;
  }
  return pairs > 0 ? sum / pairs : 0.0;
}

std::vector<double> acceleration_per_frame(const Positions& a) {
  std::vector<double> out(std::max(a.frames, 0), 0.0);
  if (a.frames < 3 || a.joints == 0) return out;
  const double scale = 0.01 * a.fps * a.fps;  // cm per frame^2 -> m/s^2
  for (int f = 1; f + 1 < a.frames; ++f) {
    double sum = 0.0;
    for (int j = 0; j < a.joints; ++j) {
      const glm::dvec3 acc =
          glm::dvec3(a.at(f + 1, j)) - 2.0 * glm::dvec3(a.at(f, j)) + glm::dvec3(a.at(f - 1, j));
      sum += glm::dot(acc, acc) * scale * scale;
    }
    out[f] = std::sqrt(sum / a.joints);
  }
  return out;
}

std::vector<char> frames_near(int frames, const std::vector<int>& centres, int radius) {
  std::vector<char> near(std::max(frames, 0), 0);
  for (int c : centres) {
    for (int f = std::max(0, c - radius); f <= std::min(frames - 1, c + radius); ++f) near[f] = 1;
  }
  return near;
}

double joint_smoothness_on(const Positions& a, const std::vector<char>& on, char value) {
  const std::vector<double> acc = acceleration_per_frame(a);
  double sum = 0.0;
  int n = 0;
  for (int f = 1; f + 1 < a.frames; ++f) {  // the ends have no acceleration
    if (on[f] == value) sum += acc[f] * acc[f], ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

double foot_sliding_on(const Positions& a, const std::vector<char>& on, char value) {
  const std::vector<double> slide = foot_slide_per_frame(a);
  double sum = 0.0;
  int n = 0;
  for (int f = 1; f < a.frames; ++f) {
    if (on[f] == value) sum += slide[f], ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

double key_smoothness(const Positions& a, const std::vector<int>& key_frames, int radius) {
  return joint_smoothness_on(a, frames_near(a.frames, key_frames, radius));
}

double joint_smoothness(const Positions& a) {
  if (a.frames < 3 || a.joints == 0) return 0.0;
  double sum = 0.0;
  for (double v : acceleration_per_frame(a)) sum += v * v;
  return std::sqrt(sum / (a.frames - 2.0));
}

std::vector<double> foot_slide_per_frame(const Positions& a, float height_cm) {
  std::vector<double> out(std::max(a.frames, 0), 0.0);
  if (a.frames < 2 || a.feet.empty()) return out;
  for (int f = 1; f < a.frames; ++f) {
    double sum = 0.0;
    for (int j : a.feet) {
      const float floor = a.floor_cm[j];
      const Vec3& p0 = a.at(f - 1, j);
      const Vec3& p1 = a.at(f, j);
      if (p0.y - floor < height_cm && p1.y - floor < height_cm) sum += std::hypot(p1.x - p0.x, p1.z - p0.z);
    }
    out[f] = sum / a.feet.size();
  }
  return out;
}

std::vector<char> stance_per_frame(const Positions& a, float height_cm, float speed_cm_s) {
  std::vector<char> out(std::max(a.frames, 0), 0);
  if (a.frames < 2 || a.feet.empty()) return out;
  const float step = speed_cm_s / a.fps;  // cm a frame
  for (int f = 1; f < a.frames; ++f) {
    for (int j : a.feet) {
      const float floor = a.floor_cm[j];
      const Vec3 &p0 = a.at(f - 1, j), &p1 = a.at(f, j);
      if (p0.y - floor < height_cm && p1.y - floor < height_cm && distance(p0, p1) < step) out[f] = 1;
    }
  }
  out[0] = out[1];
  return out;
}

double stance_share(const Positions& a, float height_cm, float speed_cm_s) {
  if (a.frames < 2 || a.feet.empty()) return 0.0;
  const std::vector<char> on = stance_per_frame(a, height_cm, speed_cm_s);
  return static_cast<double>(std::count(on.begin() + 1, on.end(), 1)) / (a.frames - 1);
}

int still_frames_at_end(const Positions& a, float speed_cm_s) {
  if (a.feet.empty()) return 0;
  const float step = speed_cm_s / a.fps;
  int still = 0;
  for (int f = a.frames - 1; f >= 1; --f, ++still) {
    for (int j : a.feet)
      if (distance(a.at(f - 1, j), a.at(f, j)) >= step) return still;
  }
  return still;
}

double foot_sliding_cm(const Positions& a, float height_cm) {
  if (a.frames < 2) return 0.0;
  double sum = 0.0;
  for (double v : foot_slide_per_frame(a, height_cm)) sum += v;
  return sum / (a.frames - 1.0);
}

double motion_fluency(const Positions& a, int lag) {
  const int n = a.frames - lag;
  if (n < 2 || a.joints == 0) return 0.0;
  double sum = 0.0;
  int count = 0;
  for (int j = 0; j < a.joints; ++j) {
    for (int axis = 0; axis < 3; ++axis) {
      double mean = 0.0;
      for (int f = 0; f < a.frames; ++f) mean += a.at(f, j)[axis];
      mean /= a.frames;
      double var = 0.0;
      for (int f = 0; f < a.frames; ++f) var += (a.at(f, j)[axis] - mean) * (a.at(f, j)[axis] - mean);
      if (var / a.frames <= 1e-6) continue;
      // Pearson correlation of x[0, n) with x[lag, lag + n), each with its own mean.
      double ma = 0.0, mb = 0.0;
      for (int f = 0; f < n; ++f) ma += a.at(f, j)[axis], mb += a.at(f + lag, j)[axis];
      ma /= n, mb /= n;
      double sab = 0.0, saa = 0.0, sbb = 0.0;
      for (int f = 0; f < n; ++f) {
        const double da = a.at(f, j)[axis] - ma, db = a.at(f + lag, j)[axis] - mb;
        sab += da * db, saa += da * da, sbb += db * db;
      }
      if (saa <= 0.0 || sbb <= 0.0) continue;
      sum += sab / std::sqrt(saa * sbb);
      ++count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}

}  // namespace mofa

#include "clip/heading.h"

#include <cmath>

#include "skeleton/symmetry.h"

namespace mofa {

HeadingAxis heading_axis(const Skeleton& skeleton) {
  HeadingAxis fallback;
  Symmetry sym;
  if (!find_symmetry(skeleton, &sym, nullptr)) return fallback;
  const int n = skeleton.num_joints();
  // Rest pose = all local rotations identity: every frame lines up with the
  // root's, and rest positions are offset sums.
  std::vector<Vec3> rest(n, Vec3(0.0f));
  std::vector<int> depth(n, 0);
  float extent = 0.0f;
  for (int j = 1; j < n; ++j) {
    rest[j] = rest[skeleton.parents[j]] + skeleton.offsets[j];
    depth[j] = depth[skeleton.parents[j]] + 1;
    extent = std::max(extent, glm::length(rest[j]));
  }
  // Pairs nearer the root follow the anchor's rotation more rigidly; among
  // pairs at one depth the widest is the least sensitive to rounding.
  // Coincident pairs (CMU's LHipJoint/RHipJoint sit on the root) carry no
  // direction and are skipped.
  const float min_separation = std::max(1e-3f * extent, 1e-6f);
  int best = -1, best_depth = 0;
  float best_sep = 0.0f;
  for (int j = 0; j < n; ++j) {
    if (sym.side[j] != Side::kLeft) continue;
    const float sep = glm::length(rest[j] - rest[sym.partner[j]]);
    if (sep <= min_separation) continue;
    if (best < 0 || depth[j] < best_depth || (depth[j] == best_depth && sep > best_sep)) {
      best = j, best_depth = depth[j], best_sep = sep;
    }
  }
  if (best < 0) return fallback;
  // The anchor: the nearest common ancestor of the pair (a centre joint).
  int a = skeleton.parents[best], b = skeleton.parents[sym.partner[best]];
  while (a != b) {
    if (a > b) {
      a = skeleton.parents[a];
    } else {
      b = skeleton.parents[b];
    }
  }
  HeadingAxis axis;
  axis.anchor = a;
  axis.left = (rest[best] - rest[sym.partner[best]]) / best_sep;
  return axis;
}

float heading_of(const Skeleton& skeleton, const HeadingAxis& axis, const Quat* local_rotations) {
  Quat g = local_rotations[axis.anchor];
  for (int j = skeleton.parents[axis.anchor]; j >= 0; j = skeleton.parents[j]) g = local_rotations[j] * g;
  const Vec3 left = g * axis.left;
  // forward = left x (0,1,0) = (-left.z, 0, left.x).
  const float fx = -left.z, fz = left.x;
  if (fx == 0.0f && fz == 0.0f) return 0.0f;
  return wrap_angle(std::atan2(fx, fz));
}

std::vector<float> clip_headings(const Clip& clip) {
  const HeadingAxis axis = heading_axis(clip.skeleton);
  std::vector<float> h(static_cast<size_t>(std::max(clip.num_frames, 0)));
  for (int f = 0; f < clip.num_frames; ++f) h[f] = heading_of(clip.skeleton, axis, clip.frame_rotations(f));
  return h;
}

float wrap_angle(float radians) {
  constexpr double kPi = 3.14159265358979323846;
  double a = std::remainder(static_cast<double>(radians), 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  float out = static_cast<float>(a);
  // Rounding to float can land on -pi; keep the half-open range.
  if (out <= -static_cast<float>(kPi)) out = static_cast<float>(kPi);
  return out;
}

}  // namespace mofa

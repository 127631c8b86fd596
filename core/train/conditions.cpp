#include "train/conditions.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

#include "clip/representation.h"
#include "model/generate_conditions.h"
#include "path/path_spline.h"

namespace mofa {

std::vector<int> sample_distinct(int n, int k, TrainRng& rng) {
  assert(k >= 0 && k <= n);
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  for (int i = 0; i < k; ++i) std::swap(all[i], all[uniform_int(rng, i, n - 1)]);
  all.resize(k);
  std::sort(all.begin(), all.end());
  return all;
}

std::vector<int> sample_keyframes(int length, int spacing_lo, int spacing_hi, TrainRng& rng) {
  assert(length >= 1 && spacing_lo >= 1 && spacing_lo <= spacing_hi);
  const int spacing = static_cast<int>(uniform_int(rng, spacing_lo, spacing_hi));
  const int offset = static_cast<int>(uniform_int(rng, 0, std::min(spacing, length) - 1));
  std::vector<int> candidates;
  for (int f = offset; f < length; f += spacing) candidates.push_back(f);
  const int n = static_cast<int>(candidates.size());
  const int count = static_cast<int>(uniform_int(rng, 1, n));
  std::vector<int> keys;
  for (int i : sample_distinct(n, count, rng)) keys.push_back(candidates[i]);
  return keys;
}

TrajMaskMode sample_traj_mask_mode(const TrajMaskConfig& c, TrainRng& rng) {
  const double total = double(c.dense) + c.ground + c.facing + c.sparse + c.none + c.drawn;
  assert(total > 0);
  double u = uniform01(rng) * total;
  if ((u -= c.dense) < 0) return TrajMaskMode::kDense;
  if ((u -= c.ground) < 0) return TrajMaskMode::kGround;
  if ((u -= c.facing) < 0) return TrajMaskMode::kFacing;
  if ((u -= c.sparse) < 0) return TrajMaskMode::kSparse;
  if ((u -= c.drawn) < 0) return TrajMaskMode::kDrawn;
  // Rounding can leave u a hair above the last weight; it is still "none"
  // unless none has no weight at all, then the last mode that has one.
  if (c.none > 0) return TrajMaskMode::kNone;
  return c.drawn > 0    ? TrajMaskMode::kDrawn
         : c.sparse > 0 ? TrajMaskMode::kSparse
         : c.facing > 0 ? TrajMaskMode::kFacing
         : c.ground > 0 ? TrajMaskMode::kGround
                        : TrajMaskMode::kDense;
}

void fill_traj_mask(TrajMaskMode mode, int length, const TrajMaskConfig& c, TrainRng& rng, float* mask) {
  std::fill(mask, mask + static_cast<size_t>(length) * kTrajectorySize, 0.0f);
  switch (mode) {
    case TrajMaskMode::kDense:
      std::fill(mask, mask + static_cast<size_t>(length) * kTrajectorySize, 1.0f);
      break;
    case TrajMaskMode::kGround:
      for (int f = 0; f < length; ++f) {
        mask[f * kTrajectorySize + kTrajRootX] = 1.0f;
        mask[f * kTrajectorySize + kTrajRootZ] = 1.0f;
      }
      break;
    case TrajMaskMode::kFacing:
      for (int f = 0; f < length; ++f) {
        for (int ch : {kTrajRootX, kTrajRootZ, kTrajHeadingCos, kTrajHeadingSin, kTrajHeadingRate})
          mask[f * kTrajectorySize + ch] = 1.0f;
      }
      break;
    case TrajMaskMode::kSparse: {
      const int hi = std::min(c.sparse_max, length);
      const int lo = std::min(c.sparse_min, hi);
      const int count = static_cast<int>(uniform_int(rng, lo, hi));
      for (int f : sample_distinct(length, count, rng)) {
        // A waypoint, a waypoint that faces somewhere, or a key with its
        // root; a lone frame has no dh/dt (generate_conditions derives it
        // from neighbours).
        const int kind = static_cast<int>(uniform_int(rng, 0, 2));
        float* row = mask + f * kTrajectorySize;
        row[kTrajRootX] = row[kTrajRootZ] = 1.0f;
        if (kind >= 1) row[kTrajHeadingCos] = row[kTrajHeadingSin] = 1.0f;
        if (kind == 2) row[kTrajRootY] = 1.0f;
      }
      break;
    }
    case TrajMaskMode::kNone:
    case TrajMaskMode::kDrawn:
      break;
  }
}

void drawn_trajectory(const Clip& w, int every, float turn_heading_deg, std::vector<float>* traj,
                      std::vector<float>* mask) {
  const int length = w.num_frames;
  // Where the capture comes to rest: the last frame more than 5 cm from
  // where it ends. A person draws the path to there; the editor's stand at
  // end holds it.
  const Vec3 end = w.root_positions.back();
  int last = length - 1;
  while (last > 0 && std::hypot(w.root_positions[last].x - end.x, w.root_positions[last].z - end.z) <= 5.0f)
    --last;
  const int traced = last + 1 < length - 1 ? last + 1 : length;  // frames the points cover
  GenerateRequest r;
  r.frames = length;
  r.path = request_path(control_points_from_clip(w, w.fps, traced, every, turn_heading_deg), false, true, length);
  FeatureStats unit;  // raw values are all that is read here
  const int C = motion_feature_size(w.skeleton.num_joints());
  unit.mean.assign(C, 0.0f);
  unit.std.assign(C, 1.0f);
  const GenerateConditions g = build_generate_conditions(r, w.skeleton, unit);
  *traj = g.traj;
  *mask = g.traj_mask;
}

}  // namespace mofa

#include "model/generate_conditions.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "clip/heading.h"
#include "clip/representation.h"
#include "model/path_rests.h"
#include "model/stand.h"

namespace mofa {
namespace {

// One pose at its root as a one-frame clip: motion_features then gives
// exactly the row the representation would (dh/dt is 0 there and unused).
std::vector<float> keyframe_row(const Keyframe& k, const Skeleton& skeleton) {
  Clip c;
  c.skeleton = skeleton;
  c.fps = kModelFps;
  c.num_frames = 1;
  c.rotations.resize(k.local_rotations.size());
  for (size_t j = 0; j < k.local_rotations.size(); ++j) c.rotations[j] = glm::normalize(k.local_rotations[j]);
  c.root_positions = {k.has_root ? k.root_position : Vec3(0.0f)};
  return motion_features(c);  // 1 x C
}

}  // namespace

GenerateConditions build_generate_conditions(const GenerateRequest& r, const Skeleton& skeleton,
                                             const FeatureStats& stats) {
  const int T = r.frames, J = skeleton.num_joints();
  const int local = local_feature_size(J), C = motion_feature_size(J), off = trajectory_offset(J);
  assert(static_cast<int>(stats.mean.size()) == C && static_cast<int>(stats.std.size()) == C);
  GenerateConditions g;
  g.frames = T;
  g.joints = J;
  g.keys.assign(static_cast<size_t>(T) * local, 0.0f);
  g.key_mask.assign(T, 0.0f);
  g.key_joints.assign(static_cast<size_t>(T) * J, 0.0f);
  g.traj.assign(static_cast<size_t>(T) * kTrajectorySize, 0.0f);
  g.traj_mask.assign(static_cast<size_t>(T) * kTrajectorySize, 0.0f);
  g.known.assign(static_cast<size_t>(T) * C, 0.0f);
  g.known_raw.assign(static_cast<size_t>(T) * C, 0.0f);
  g.known_mask.assign(static_cast<size_t>(T) * C, 0.0f);

  std::vector<float> traj_raw(g.traj.size(), 0.0f);
  auto set_traj = [&](int f, int channel, float value) {
    traj_raw[static_cast<size_t>(f) * kTrajectorySize + channel] = value;
    g.traj_mask[static_cast<size_t>(f) * kTrajectorySize + channel] = 1.0f;
  };
  for (const PathPoint& p : r.path) {
    set_traj(p.frame, kTrajRootX, p.x);
    set_traj(p.frame, kTrajRootZ, p.z);
    if (p.has_height) set_traj(p.frame, kTrajRootY, p.y);
    if (p.has_heading) {
      set_traj(p.frame, kTrajHeadingCos, std::cos(p.heading));
      set_traj(p.frame, kTrajHeadingSin, std::sin(p.heading));
    }
  }
  std::vector<std::vector<float>> rows;
  for (const Keyframe& k : r.keyframes) {
    const std::vector<float> row = keyframe_row(k, skeleton);  // C
    g.key_mask[k.frame] = 1.0f;
    float* held = &g.key_joints[static_cast<size_t>(k.frame) * J];
    if (k.joints.empty()) {
      std::fill(held, held + J, 1.0f);
    } else {
      for (int j : k.joints) held[j] = 1.0f;
      g.any_partial = true;
    }
    float* keys = &g.keys[static_cast<size_t>(k.frame) * local];
    for (int c = 0; c < local; ++c) keys[c] = held[c / kRot6Size] != 0.0f ? (row[c] - stats.mean[c]) / stats.std[c] : 0.0f;
    if (k.has_root && k.joints.empty()) {
      for (int c = kTrajRootX; c <= kTrajHeadingSin; ++c) set_traj(k.frame, c, row[off + c]);
    }
    rows.push_back(row);
  }
  // dh/dt wherever the heading is given on a frame and on a neighbour, as
  // the representation computes it (heading_rates): training reveals it
  // with the heading, so a path that faces somewhere is one the model knows.
  auto heading_at = [&](int f, float* h) {
    const size_t i = static_cast<size_t>(f) * kTrajectorySize;
    if (f < 0 || f >= T || g.traj_mask[i + kTrajHeadingCos] == 0.0f) return false;
    *h = std::atan2(traj_raw[i + kTrajHeadingSin], traj_raw[i + kTrajHeadingCos]);
    return true;
  };
  for (int f = 0; f < T; ++f) {
    float h = 0.0f, prev = 0.0f, next = 0.0f;
    if (!heading_at(f, &h)) continue;
    const bool before = heading_at(f - 1, &prev), after = heading_at(f + 1, &next);
    if (!before && !after) continue;
    const float rate = before && after ? (wrap_angle(h - prev) + wrap_angle(next - h)) * 0.5f
                       : before        ? wrap_angle(h - prev)
                                       : wrap_angle(next - h);
    set_traj(f, kTrajHeadingRate, rate * kModelFps);
  }
  g.traj = traj_raw;

  auto keep_traj = [&](int f, int only = -1) {  // the given trajectory channels of frame f (or one)
    for (int c = 0; c < kTrajectorySize; ++c) {
      const size_t t = static_cast<size_t>(f) * kTrajectorySize + c;
      if (g.traj_mask[t] == 0.0f || (only >= 0 && c != only)) continue;
      const size_t i = static_cast<size_t>(f) * C + off + c;
      g.known_raw[i] = traj_raw[t];
      g.known[i] = (traj_raw[t] - stats.mean[off + c]) / stats.std[off + c];
      g.known_mask[i] = 1.0f;
      g.any_known = true;
    }
  };
  if (r.exact_path && r.path_fit_seconds > 0.0f) {
    g.fit.frames = T;
    g.fit.value.assign(static_cast<size_t>(T) * 3, 0.0f);
    g.fit.mask.assign(static_cast<size_t>(T) * 3, 0.0f);
    std::vector<char> on_path(T, 0);
    for (const PathPoint& p : r.path) on_path[p.frame] = 1;
    for (const PathPoint& p : r.path) {
      // A waypoint (no path frame beside it) is a place to be at: kept exact.
      if ((p.frame == 0 || !on_path[p.frame - 1]) && (p.frame + 1 == T || !on_path[p.frame + 1])) {
        keep_traj(p.frame);
        continue;
      }
      float* v = &g.fit.value[static_cast<size_t>(p.frame) * 3];
      float* m = &g.fit.mask[static_cast<size_t>(p.frame) * 3];
      v[0] = p.x, v[1] = p.z, m[0] = m[1] = 1.0f;
      if (p.has_heading) v[2] = p.heading, m[2] = 1.0f;
      if (p.has_height) keep_traj(p.frame, kTrajRootY);
    }
    // Where the path ends in a stop it is a place to stand, exact: fitted,
    // the model's root walked on past a held end by 33 cm on a 1.5 m/s walk
    // (the fit's one-sided blend lags a ramp). Still fitted there too, so the
    // frames before it see the stop. Every rest exact (also mid-path and
    // from the start) cost 8-10% JS on the validation side's drawn paths.
    int start = T, end = -1;
    for (const PathPoint& p : r.path) start = std::min(start, p.frame), end = std::max(end, p.frame);
    for (const FrameSpan& s : path_rests(r.path))
      for (int f = s.first; s.first > start && s.last == end && f <= s.last; ++f) keep_traj(f);
  } else if (r.exact_path) {
    for (const PathPoint& p : r.path) keep_traj(p.frame);
  }
  if (r.exact_path) g.stand = stand_spans(r.path, leg_key_frames(r.keyframes, skeleton));
  if (!r.exact_keyframes) return g;
  for (size_t i = 0; i < r.keyframes.size(); ++i) {
    const int f = r.keyframes[i].frame;
    const size_t base = static_cast<size_t>(f) * C;
    const float* held = &g.key_joints[static_cast<size_t>(f) * J];
    for (int c = 0; c < C; ++c) {
      const bool given = c < local ? held[c / kRot6Size] != 0.0f
                                   : g.traj_mask[static_cast<size_t>(f) * kTrajectorySize + (c - local)] != 0.0f;
      if (!given) continue;
      const float raw =
          c < local ? rows[i][c] : traj_raw[static_cast<size_t>(f) * kTrajectorySize + (c - local)];
      g.known_raw[base + c] = raw;
      g.known[base + c] = (raw - stats.mean[c]) / stats.std[c];
      g.known_mask[base + c] = 1.0f;
      g.any_known = true;
    }
  }
  return g;
}

}  // namespace mofa

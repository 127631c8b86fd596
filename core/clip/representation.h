// The motion representation the model sees (docs/representation.md).
//
// Per frame, row-major, frames x motion_feature_size(J) floats:
//   [ m1: J x 6D local rotations, root's heading removed | t: 6 trajectory ]
//   m1 joint j at [6j, 6j+6): rot6 (rotation.h) of the local rotation; for
//      the root, of quat_from_yaw(-heading) * R_root.
//   t at [6J, 6J+6): root x, y, z (cm, world), cos h, sin h, dh/dt (rad/s,
//      the wrapped frame-to-frame change; central difference, one-sided at
//      the ends, 0 for a single frame).
// m1 alone ("local motion") does not change when a clip is turned about Y
// or moved; m2 = [m1 | t] ("global motion") is the whole row. The inverse
// uses x, y, z, cos h, sin h; dh/dt is redundant (for the model) and ignored.
#pragma once

#include <vector>

#include "clip/clip.h"
#include "clip/heading.h"

namespace mofa {

constexpr int kRot6Size = 6;
constexpr int kTrajectorySize = 6;
// Channels of t, relative to trajectory_offset(J).
enum TrajectoryChannel : int {
  kTrajRootX = 0,
  kTrajRootY = 1,
  kTrajRootZ = 2,
  kTrajHeadingCos = 3,
  kTrajHeadingSin = 4,
  kTrajHeadingRate = 5,
};

constexpr int local_feature_size(int joints) { return joints * kRot6Size; }
constexpr int trajectory_offset(int joints) { return local_feature_size(joints); }
constexpr int motion_feature_size(int joints) { return local_feature_size(joints) + kTrajectorySize; }

// frames x motion_feature_size(J), row-major. Empty for an empty clip.
std::vector<float> motion_features(const Clip& clip);

// The inverse: rows of motion_feature_size(skeleton.num_joints()) floats.
// Rotations come back by Gram-Schmidt, so any 6 numbers with independent
// halves decode. False (out untouched) for non-finite values, a degenerate
// 6D block or a zero (cos h, sin h).
bool clip_from_features(const Skeleton& skeleton, float fps, const float* features, int frames, Clip* out);

// t alone: frames x kTrajectorySize, the same numbers motion_features puts
// in its last columns.
std::vector<float> trajectory_features(const Clip& clip);

// Where the root goes on the ground, for drawing and editing paths.
struct GroundPoint {
  float x = 0.0f, z = 0.0f;  // cm
  float heading = 0.0f;      // radians, 0 faces +Z (heading.h)
};
std::vector<GroundPoint> ground_path(const Clip& clip);
// From feature rows (motion_feature_size(joints) floats each).
std::vector<GroundPoint> ground_path(const float* features, int frames, int joints);

// Heading rates (rad/s) of a heading sequence sampled at fps, as t stores.
std::vector<float> heading_rates(const std::vector<float>& headings, float fps);

}  // namespace mofa

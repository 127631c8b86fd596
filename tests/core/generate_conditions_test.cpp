// A request as the model's conditions: keyframe rows are the
// representation's (heading removed), trajectory channels only where given
// (dh/dt only where a frame and a neighbour have headings, as training
// gives it), keyframe roots win over path points, exact keyframes mark the
// m1 row and the given trajectory channels.
#include "model/generate_conditions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clip/representation.h"
#include "clip_fixtures.h"

namespace mofa {
namespace {

constexpr int kT = 30;

FeatureStats stats_for(int joints) {
  FeatureStats st;
  const int C = motion_feature_size(joints);
  for (int c = 0; c < C; ++c) {
    st.mean.push_back(0.01f * c);
    st.std.push_back(1.0f + 0.1f * c);
  }
  return st;
}

TEST(GenerateConditions, KeyframeRowsAreTheRepresentationWithoutHeading) {
  const Skeleton s = test::world_aligned_skeleton();
  const int J = s.num_joints(), local = local_feature_size(J), C = motion_feature_size(J);
  const FeatureStats st = stats_for(J);
  const Clip clip = test::random_clip(s, 1, 11);
  GenerateRequest r;
  r.frames = kT;
  Keyframe k;
  k.frame = 7;
  k.local_rotations.assign(clip.rotations.begin(), clip.rotations.end());
  k.root_position = Vec3(120, 85, -40);
  r.keyframes = {k};
  // The same pose turned by a yaw has the same m1 row.
  Keyframe turned = k;
  turned.frame = 20;
  turned.has_root = false;
  turned.local_rotations[0] = quat_from_yaw(1.3f) * turned.local_rotations[0];
  r.keyframes.push_back(turned);

  const GenerateConditions g = build_generate_conditions(r, s, st);
  Clip one = clip;
  one.root_positions[0] = k.root_position;
  const std::vector<float> row = motion_features(one);  // 1 x C
  EXPECT_EQ(g.key_mask[7], 1.0f);
  EXPECT_EQ(g.key_mask[20], 1.0f);
  EXPECT_EQ(g.key_mask[8], 0.0f);
  for (int c = 0; c < local; ++c) {
    EXPECT_NEAR(g.keys[7 * local + c], (row[c] - st.mean[c]) / st.std[c], 1e-6f) << c;
    EXPECT_NEAR(g.keys[20 * local + c], g.keys[7 * local + c], 1e-5f) << c;
    EXPECT_EQ(g.keys[8 * local + c], 0.0f);
  }
  // Keyframe 7's root gives x, y, z, cos, sin; keyframe 20 (no root) nothing.
  const int off = trajectory_offset(J);
  for (int c = 0; c < kTrajectorySize; ++c) {
    const float m = g.traj_mask[7 * kTrajectorySize + c];
    EXPECT_EQ(m, c == kTrajHeadingRate ? 0.0f : 1.0f) << c;
    if (m != 0.0f) {
      EXPECT_NEAR(g.traj[7 * kTrajectorySize + c], row[off + c], 1e-4f);
    }
    EXPECT_EQ(g.traj_mask[20 * kTrajectorySize + c], 0.0f);
  }
  // Exact keyframes: all of m1 at both, and the given trajectory channels.
  ASSERT_TRUE(g.any_known);
  for (int c = 0; c < C; ++c) {
    const bool traj = c >= local;
    EXPECT_EQ(g.known_mask[7 * C + c], traj && c - local == kTrajHeadingRate ? 0.0f : 1.0f) << c;
    EXPECT_EQ(g.known_mask[20 * C + c], traj ? 0.0f : 1.0f) << c;
    EXPECT_EQ(g.known_mask[8 * C + c], 0.0f);
    if (g.known_mask[7 * C + c] != 0.0f) {
      EXPECT_NEAR(g.known_raw[7 * C + c], row[c], 1e-6f);  // the pose is normalised first
      EXPECT_NEAR(g.known[7 * C + c], (row[c] - st.mean[c]) / st.std[c], 1e-6f);
    }
  }

  r.exact_keyframes = false;
  const GenerateConditions loose = build_generate_conditions(r, s, st);
  EXPECT_FALSE(loose.any_known);
  for (float m : loose.known_mask) EXPECT_EQ(m, 0.0f);
  EXPECT_EQ(loose.keys, g.keys);
}

TEST(GenerateConditions, PathChannelsOnlyWhereGivenAndKeyframeRootsWin) {
  const Skeleton s = test::world_aligned_skeleton();
  const int J = s.num_joints();
  const FeatureStats st = stats_for(J);
  GenerateRequest r;
  r.frames = kT;
  PathPoint ground;  // a drawn path: x/z only
  ground.frame = 3;
  ground.x = 50;
  ground.z = -20;
  PathPoint full = ground;  // a waypoint with height and heading
  full.frame = 4;
  full.has_height = true;
  full.y = 80;
  full.has_heading = true;
  full.heading = 0.5f;
  PathPoint under_key = ground;
  under_key.frame = 9;
  r.path = {ground, full, under_key};
  Keyframe k;
  k.frame = 9;
  k.local_rotations.assign(J, Quat(1, 0, 0, 0));
  k.root_position = Vec3(7, 88, 9);
  r.keyframes = {k};
  const GenerateConditions g = build_generate_conditions(r, s, st);
  auto mask = [&](int f, int c) { return g.traj_mask[f * kTrajectorySize + c]; };
  auto raw = [&](int f, int c) {
    return g.traj[f * kTrajectorySize + c];
  };
  EXPECT_EQ(mask(3, kTrajRootX), 1.0f);
  EXPECT_EQ(mask(3, kTrajRootZ), 1.0f);
  EXPECT_EQ(mask(3, kTrajRootY), 0.0f);
  EXPECT_EQ(mask(3, kTrajHeadingCos), 0.0f);
  EXPECT_NEAR(raw(3, kTrajRootX), 50.0f, 1e-4f);
  EXPECT_NEAR(raw(3, kTrajRootZ), -20.0f, 1e-4f);
  for (int c = 0; c < kTrajectorySize; ++c) EXPECT_EQ(mask(4, c), c == kTrajHeadingRate ? 0.0f : 1.0f);
  EXPECT_NEAR(raw(4, kTrajRootY), 80.0f, 1e-4f);
  EXPECT_NEAR(raw(4, kTrajHeadingCos), std::cos(0.5f), 1e-5f);
  EXPECT_NEAR(raw(4, kTrajHeadingSin), std::sin(0.5f), 1e-5f);
  EXPECT_NEAR(raw(9, kTrajRootX), 7.0f, 1e-4f);  // the keyframe's, not the path's 50
  EXPECT_NEAR(raw(9, kTrajRootY), 88.0f, 1e-4f);
  for (int f = 0; f < kT; ++f) EXPECT_EQ(mask(f, kTrajHeadingRate), 0.0f);
  for (int c = 0; c < kTrajectorySize; ++c) EXPECT_EQ(mask(0, c), 0.0f);
}

}  // namespace
}  // namespace mofa

namespace mofa {
namespace {

// A path that gives its facing on consecutive frames (the editor's spline)
// also gives dh/dt there, as the representation computes it from those
// headings, through +-pi too; a lone heading gives none.
TEST(GenerateConditions, HeadingsOnNeighbouringFramesGiveTheirRate) {
  const Skeleton s = test::world_aligned_skeleton();
  const int J = s.num_joints();
  const FeatureStats st = stats_for(J);
  GenerateRequest r;
  r.frames = kT;
  const std::vector<float> headings = {3.0f, 3.1f, -3.1f, -3.0f};  // a turn through pi
  for (int i = 0; i < 4; ++i) {
    PathPoint p;
    p.frame = 2 + i;
    p.has_heading = true;
    p.heading = headings[i];
    r.path.push_back(p);
  }
  PathPoint lone;
  lone.frame = 9;
  lone.has_heading = true;
  lone.heading = 1.0f;
  r.path.push_back(lone);
  const GenerateConditions g = build_generate_conditions(r, s, st);
  const std::vector<float> want = heading_rates(headings, kModelFps);
  for (int i = 0; i < 4; ++i) {
    const size_t t = (2 + i) * kTrajectorySize + kTrajHeadingRate;
    ASSERT_EQ(g.traj_mask[t], 1.0f) << i;
    EXPECT_NEAR(g.traj[t], want[i], 1e-3f)
        << i;
    EXPECT_LT(std::abs(want[i]), 0.25f * kModelFps);  // the small step it is, not 2 pi
  }
  EXPECT_EQ(g.traj_mask[9 * kTrajectorySize + kTrajHeadingRate], 0.0f);
  EXPECT_EQ(g.traj_mask[1 * kTrajectorySize + kTrajHeadingRate], 0.0f);
}

// Exact path: the given channels of every path point are kept (and only
// those); without it, and with no keys, nothing is.
TEST(GenerateConditions, ExactPathKeepsTheGivenChannels) {
  const Skeleton s = test::world_aligned_skeleton();
  const int J = s.num_joints(), C = motion_feature_size(J), off = trajectory_offset(J);
  const FeatureStats st = stats_for(J);
  GenerateRequest r;
  r.frames = kT;
  r.exact_keyframes = false;
  r.path_fit_seconds = 0.0f;  // imputed on every frame, not fitted (below)
  PathPoint p;
  p.frame = 4;
  p.x = 30;
  p.z = 70;
  r.path = {p};
  p.frame = 9;
  p.has_heading = true;
  p.heading = 0.5f;
  r.path.push_back(p);
  const GenerateConditions g = build_generate_conditions(r, s, st);
  ASSERT_TRUE(g.any_known);
  for (int c = 0; c < C; ++c) {
    const int t = c - off;
    const bool xz = t == kTrajRootX || t == kTrajRootZ;
    const bool heading = t == kTrajHeadingCos || t == kTrajHeadingSin;
    EXPECT_EQ(g.known_mask[4 * C + c], xz ? 1.0f : 0.0f) << c;
    EXPECT_EQ(g.known_mask[9 * C + c], xz || heading ? 1.0f : 0.0f) << c;
    EXPECT_EQ(g.known_mask[5 * C + c], 0.0f) << c;
  }
  EXPECT_FLOAT_EQ(g.known_raw[4 * C + off + kTrajRootX], 30.0f);
  EXPECT_NEAR(g.known_raw[9 * C + off + kTrajHeadingSin], std::sin(0.5f), 1e-6f);
  r.exact_path = false;
  EXPECT_FALSE(build_generate_conditions(r, s, st).any_known);
  // Fitted, not kept: where the path runs over consecutive frames (5 joins
  // 4) its x, z and heading become the fit's target; a lone waypoint (9)
  // stays exact.
  r.exact_path = true;
  r.path_fit_seconds = 0.5f;
  p.frame = 5;
  p.has_heading = false;
  r.path.insert(r.path.begin() + 1, p);
  const GenerateConditions fit = build_generate_conditions(r, s, st);
  ASSERT_TRUE(fit.fit.any());
  EXPECT_FLOAT_EQ(fit.fit.value[4 * 3 + 0], 30.0f);
  EXPECT_EQ(fit.fit.mask[5 * 3 + 0], 1.0f);
  EXPECT_EQ(fit.fit.mask[4 * 3 + 2], 0.0f);  // no heading given there
  EXPECT_EQ(fit.fit.mask[9 * 3 + 0], 0.0f);
  EXPECT_EQ(fit.known_mask[4 * C + off + kTrajRootX], 0.0f);
  EXPECT_EQ(fit.known_mask[9 * C + off + kTrajRootX], 1.0f);
  EXPECT_EQ(fit.known_mask[9 * C + off + kTrajHeadingCos], 1.0f);
}

TEST(GenerateConditions, APartialKeyHoldsOnlyItsJointsAndNoRoot) {
  const Skeleton s = test::world_aligned_skeleton();
  const int J = s.num_joints(), C = motion_feature_size(J), local = local_feature_size(J);
  const FeatureStats st = stats_for(J);
  GenerateRequest r;
  r.frames = kT;
  Keyframe k;
  k.frame = 6;
  k.local_rotations.assign(J, quat_from_axis_angle(Vec3(1, 0, 0), 0.4f));
  k.root_position = Vec3(50, 90, 20);
  k.joints = {1, 3};
  r.keyframes = {k};
  const GenerateConditions g = build_generate_conditions(r, s, st);
  EXPECT_TRUE(g.any_partial);
  for (int j = 0; j < J; ++j) {
    const bool held = j == 1 || j == 3;
    EXPECT_EQ(g.key_joints[6 * J + j], held ? 1.0f : 0.0f) << j;
    for (int c = 6 * j; c < 6 * j + 6; ++c) {
      EXPECT_EQ(g.known_mask[6 * C + c], held ? 1.0f : 0.0f) << c;
      if (!held) {
        EXPECT_EQ(g.keys[6 * local + c], 0.0f) << c;
      }
    }
  }
  for (int c = local; c < C; ++c) EXPECT_EQ(g.known_mask[6 * C + c], 0.0f) << "no root: " << c;
  for (int c = 0; c < kTrajectorySize; ++c) EXPECT_EQ(g.traj_mask[6 * kTrajectorySize + c], 0.0f);
  // A whole key holds every joint.
  r.keyframes[0].joints.clear();
  const GenerateConditions w = build_generate_conditions(r, s, st);
  EXPECT_FALSE(w.any_partial);
  for (int j = 0; j < J; ++j) EXPECT_EQ(w.key_joints[6 * J + j], 1.0f);
  EXPECT_EQ(w.traj_mask[6 * kTrajectorySize + kTrajRootX], 1.0f);
}

// Where a drawn path ends in a stop (stand_at_end's held frames) the root
// is kept exact, and still fitted, so the frames before see the stop;
// while it moves it is only fitted.
TEST(GenerateConditions, AFittedPathIsExactWhereItStops) {
  const Skeleton s = test::world_aligned_skeleton();
  const int J = s.num_joints(), C = motion_feature_size(J), off = trajectory_offset(J);
  GenerateRequest r;
  r.frames = kT;
  r.path_fit_seconds = 0.5f;
  for (int f = 0; f < kT; ++f) {
    PathPoint p;
    p.frame = f;
    p.z = 5.0f * std::min(f, 15);  // walks 15 frames, then holds 15
    r.path.push_back(p);
  }
  const GenerateConditions g = build_generate_conditions(r, s, stats_for(J));
  for (int f = 0; f < kT; ++f) {
    EXPECT_EQ(g.fit.mask[f * 3 + 1], 1.0f) << f;
    EXPECT_EQ(g.known_mask[f * C + off + kTrajRootZ], f >= 15 ? 1.0f : 0.0f) << f;
  }
  EXPECT_FLOAT_EQ(g.known_raw[20 * C + off + kTrajRootZ], 75.0f);
  // A hold that walks on again, or one the path starts with, stays fitted.
  for (int f = 25; f < kT; ++f) r.path[f].z += 5.0f * (f - 24);
  const GenerateConditions on = build_generate_conditions(r, s, stats_for(J));
  for (int f = 0; f < kT; ++f) EXPECT_EQ(on.known_mask[f * C + off + kTrajRootZ], 0.0f) << f;
  for (PathPoint& p : r.path) p.z = 0.0f;
  const GenerateConditions still = build_generate_conditions(r, s, stats_for(J));
  for (int f = 0; f < kT; ++f) EXPECT_EQ(still.known_mask[f * C + off + kTrajRootZ], 0.0f) << f;
}

}  // namespace
}  // namespace mofa

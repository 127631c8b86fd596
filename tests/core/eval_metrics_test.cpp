// The metrics of core/eval on constructed clips whose answer is known by
// hand (docs/metrics.md has the definitions).
#include <gtest/gtest.h>

#include "clip/heading.h"
#include "clip_fixtures.h"
#include "eval/clip_metrics.h"
#include "eval/metrics.h"

using namespace mofa;

namespace {

Clip still(int frames) { return test::still_clip(test::world_aligned_skeleton(), frames, 20.0f); }

Clip shifted(Clip c, Vec3 by) {
  for (Vec3& p : c.root_positions) p += by;
  return c;
}

TEST(EvalMetrics, MpjpeIsTheMeanJointDistance) {
  const Clip a = still(10);
  EXPECT_NEAR(mpjpe_cm(Positions(a), Positions(a)), 0.0, 1e-9);
  EXPECT_NEAR(mpjpe_cm(Positions(a), Positions(shifted(a, Vec3(3, 4, 0)))), 5.0, 1e-4);
}

TEST(EvalMetrics, KmpjpeLooksOnlyAtTheKeyframesAndCanAlign) {
  const Clip a = test::random_clip(test::world_aligned_skeleton(), 20, 7, 0.5f);
  Clip b = a;
  b.root_positions[10] += Vec3(10, 0, 0);
  EXPECT_NEAR(kmpjpe_cm(a, b, {5}, false), 0.0, 1e-5);
  EXPECT_NEAR(kmpjpe_cm(a, b, {10}, false), 10.0, 1e-3);
  EXPECT_NEAR(kmpjpe_cm(a, b, {5, 10}, false), 5.0, 1e-3);
  // Standing elsewhere and facing elsewhere is no error once aligned; a
  // changed joint still is.
  b.frame_rotations(10)[0] = quat_from_yaw(1.0f) * b.frame_rotations(10)[0];
  EXPECT_GT(kmpjpe_cm(a, b, {10}, false), 10.0);
  EXPECT_NEAR(kmpjpe_cm(a, b, {10}, true), 0.0, 1e-3);
  b.frame_rotations(10)[3] = quat_from_axis_angle(Vec3(1, 0, 0), 1.0f) * b.frame_rotations(10)[3];
  EXPECT_GT(kmpjpe_cm(a, b, {10}, true), 0.5);
  EXPECT_EQ(kmpjpe_cm(a, b, {}, false), 0.0);
}

TEST(EvalMetrics, TrajectoryErrorIsTheMeanRootDistance) {
  const Clip a = still(10);
  Clip b = shifted(a, Vec3(0, 0, 2));
  b.root_positions[0] += Vec3(0, 0, 10);  // one frame 12 cm off, nine 2 cm
  EXPECT_NEAR(trajectory_error_cm(b, a), (12.0 + 9 * 2.0) / 10, 1e-4);
  // On the ground a change of height does not count, a step sideways does.
  b.root_positions[3] += Vec3(3, 4, 0);
  EXPECT_NEAR(trajectory_error_cm(b, a, true), (12.0 + 8 * 2.0 + std::sqrt(9.0 + 4.0)) / 10, 1e-4);
  EXPECT_NEAR(trajectory_error_cm(b, a), (12.0 + 8 * 2.0 + std::sqrt(9.0 + 16.0 + 4.0)) / 10, 1e-4);
}

TEST(EvalMetrics, DiversityIsTheMeanPairwiseDistance) {
  const Clip a = still(5);
  std::vector<Positions> samples = {Positions(a), Positions(shifted(a, Vec3(1, 0, 0))),
                                    Positions(shifted(a, Vec3(2, 0, 0)))};
  EXPECT_NEAR(diversity_cm(samples), (1.0 + 2.0 + 1.0) / 3, 1e-4);
  samples.erase(samples.begin() + 1, samples.end());
  EXPECT_EQ(diversity_cm(samples), 0.0);
}

TEST(EvalMetrics, JointSmoothnessIsTheRmsAcceleration) {
  // The whole body accelerating at 2 m/s^2 along x: every joint's
  // acceleration is 2 m/s^2.
  Clip a = still(30);
  for (int f = 0; f < 30; ++f) a.root_positions[f].x += 0.5f * 200.0f * (f / 20.0f) * (f / 20.0f);
  EXPECT_NEAR(joint_smoothness(Positions(a)), 2.0, 1e-2);
  EXPECT_NEAR(joint_smoothness(Positions(still(30))), 0.0, 1e-6);
}

TEST(EvalMetrics, KeySmoothnessLooksOnlyNearTheKeys) {
  // A 1 cm step of the whole body at frame 10: second differences of +-1 cm
  // at frames 9 and 10, i.e. 0.01 m * 20^2 = 4 m/s^2 each.
  Clip a = still(30);
  for (int f = 10; f < 30; ++f) a.root_positions[f].x += 1.0f;
  const Positions p(a);
  EXPECT_NEAR(key_smoothness(p, {10}), std::sqrt(2 * 16.0 / 5), 1e-3);  // frames 8..12
  EXPECT_NEAR(key_smoothness(p, {25}), 0.0, 1e-6);                      // far from the step
  EXPECT_NEAR(key_smoothness(p, {}), 0.0, 1e-9);
  EXPECT_GT(key_smoothness(p, {10}), joint_smoothness(p));  // the jolt, diluted by the clip in JS
}

TEST(EvalMetrics, FootSlidingCountsOnlyFramesNearTheFloor) {
  // Gliding 1 cm a frame with the feet on the floor: every foot joint slides
  // 1 cm a frame.
  Clip a = still(21);
  for (int f = 0; f < 21; ++f) a.root_positions[f].x += f;
  const Positions p(a);
  ASSERT_FALSE(p.feet.empty());
  EXPECT_NEAR(foot_sliding_cm(p), 1.0, 1e-4);
  // Lifted 20 cm from frame 10 on: only the 9 steps between frames 0..9
  // count, out of 20.
  for (int f = 10; f < 21; ++f) a.root_positions[f].y += 20.0f;
  EXPECT_NEAR(foot_sliding_cm(Positions(a)), 9.0 / 20.0, 1e-4);
  EXPECT_NEAR(foot_sliding_cm(Positions(still(21))), 0.0, 1e-9);
}

TEST(EvalMetrics, StanceCountsFramesWithAFootStillOnTheFloor) {
  // Standing: every frame stands, and the clip ends at rest.
  EXPECT_NEAR(stance_share(Positions(still(21))), 1.0, 1e-9);
  EXPECT_EQ(still_frames_at_end(Positions(still(21))), 20);
  // Creeping 1.5 cm a frame (30 cm/s at 20 fps) with both feet down, which
  // FS rates 1.5 cm: no frame stands.
  Clip creep = still(21);
  for (int f = 0; f < 21; ++f) creep.root_positions[f].x += 1.5f * f;
  EXPECT_NEAR(stance_share(Positions(creep)), 0.0, 1e-9);
  EXPECT_EQ(still_frames_at_end(Positions(creep)), 0);
  // Under 1 cm a frame it stands again; lifted (above 5 cm) it does not.
  Clip slow = still(21);
  for (int f = 0; f < 21; ++f) slow.root_positions[f].x += 0.9f * f;
  EXPECT_NEAR(stance_share(Positions(slow)), 1.0, 1e-9);
  for (int f = 11; f < 21; ++f) slow.root_positions[f].y += 20.0f;
  EXPECT_NEAR(stance_share(Positions(slow)), 10.0 / 20.0, 1e-9);  // frames 1..10 of 1..20
  // The last 5 frames still: counted from the end.
  Clip stop = creep;
  for (int f = 16; f < 21; ++f) stop.root_positions[f] = stop.root_positions[15];
  EXPECT_EQ(still_frames_at_end(Positions(stop)), 5);
}

TEST(EvalMetrics, MotionFluencyIsTheLagAutocorrelation) {
  Clip line = still(40);  // a straight glide: each moving coordinate is a ramp
  for (int f = 0; f < 40; ++f) line.root_positions[f].x += 3.0f * f;
  EXPECT_NEAR(motion_fluency(Positions(line)), 1.0, 1e-6);
  EXPECT_EQ(motion_fluency(Positions(still(40))), 0.0);  // nothing moves
  // Independent random poses every frame: no correlation five frames apart.
  const Clip noise = test::random_clip(test::world_aligned_skeleton(), 400, 3);
  EXPECT_LT(std::abs(motion_fluency(Positions(noise))), 0.15);
  EXPECT_EQ(motion_fluency(Positions(still(5))), 0.0);  // too short for the lag
}

}  // namespace

namespace {

// The editor's overlays: a clip 3 cm off its path at one point and off one
// key's pose, measured against the document's own keys and path.
TEST(EvalClipMetrics, KeysAndPathOfTheDocument) {
  Clip c = still(20);
  std::vector<PathPoint> path;
  for (int f : {0, 10, 19}) {
    PathPoint p;
    p.frame = f;
    p.x = c.root_positions[f].x + (f == 10 ? 3.0f : 0.0f);
    p.z = c.root_positions[f].z;
    path.push_back(p);
  }
  Keyframe k;
  k.frame = 5;
  k.local_rotations.assign(c.frame_rotations(5), c.frame_rotations(5) + c.num_joints());
  k.root_position = c.root_positions[5] + Vec3(0, 0, 4);
  const ClipMetrics m = measure_clip(c, {k}, path);
  EXPECT_EQ(m.keys, 1);
  EXPECT_NEAR(m.kmpjpe_cm, 4.0, 1e-4);
  k.has_root = false;  // only the pose: no error
  EXPECT_NEAR(measure_clip(c, {k}, path).kmpjpe_cm, 0.0, 1e-4);
  EXPECT_EQ(m.path_points, 3);
  EXPECT_NEAR(m.path_max_cm, 3.0, 1e-4);
  EXPECT_NEAR(m.path_mean_cm, 1.0, 1e-4);
  ASSERT_EQ(m.path_per_frame.size(), 20u);
  EXPECT_NEAR(m.path_per_frame[10], 3.0, 1e-4);
  ASSERT_EQ(m.slide_per_frame.size(), 20u);
  double sum = 0;
  for (double v : m.slide_per_frame) sum += v;
  EXPECT_NEAR(sum / 19, m.fs_cm, 1e-9);
  k.frame = 25;  // outside the clip: ignored
  EXPECT_EQ(measure_clip(c, {k}, {}).keys, 0);
}

}  // namespace

// The interpolation baseline: SLERP between keys, held outside them, root on
// the path and facing the path's heading.
#include <gtest/gtest.h>

#include "clip/heading.h"
#include "clip_fixtures.h"
#include "eval/interp.h"
#include "eval/metrics.h"

using namespace mofa;

namespace {

TEST(EvalInterp, SlerpsBetweenKeysAndHoldsOutside) {
  const Skeleton sk = test::world_aligned_skeleton();
  const int joint = 3;
  GenerateRequest req;
  req.frames = 30;
  for (auto [frame, angle] : {std::pair{10, 0.0f}, {20, 1.2f}}) {
    Keyframe k;
    k.frame = frame;
    k.local_rotations.assign(sk.num_joints(), Quat(1, 0, 0, 0));
    k.local_rotations[joint] = quat_from_axis_angle(Vec3(1, 0, 0), angle);
    k.has_root = false;
    req.keyframes.push_back(k);
  }
  const Clip c = interpolate_request(sk, req);
  ASSERT_EQ(c.num_frames, 30);
  auto angle_at = [&](int f) {
    return 2.0f * std::acos(std::min(1.0f, std::abs(c.frame_rotations(f)[joint].w)));
  };
  EXPECT_NEAR(angle_at(0), 0.0f, 1e-3);
  EXPECT_NEAR(angle_at(15), 0.6f, 1e-3);
  EXPECT_NEAR(angle_at(29), 1.2f, 1e-3);
}

TEST(EvalInterp, RootFollowsThePathAndItsHeading) {
  const Skeleton sk = test::world_aligned_skeleton();
  const Clip source = test::random_clip(sk, 40, 11, 0.4f);
  GenerateRequest req = request_from_clip(source, 0);
  req.frames = 40;
  for (int f : {0, 13, 39}) {
    Keyframe k;
    k.frame = f;
    k.local_rotations.assign(source.frame_rotations(f), source.frame_rotations(f) + sk.num_joints());
    k.root_position = source.root_positions[f];
    req.keyframes.push_back(k);
  }
  const Clip c = interpolate_request(sk, req);
  EXPECT_NEAR(trajectory_error_cm(c, source), 0.0, 1e-3);
  EXPECT_NEAR(kmpjpe_cm(c, source, {0, 13, 39}, false), 0.0, 1e-3);
  const std::vector<float> want = clip_headings(source), got = clip_headings(c);
  for (int f = 0; f < 40; ++f) EXPECT_NEAR(wrap_angle(got[f] - want[f]), 0.0f, 1e-3) << "frame " << f;
  // Between keys the pose is not the source's (the source is random).
  EXPECT_GT(mpjpe_cm(Positions(c), Positions(source)), 1.0);
}

TEST(EvalInterp, NoKeysGivesTheRestPose) {
  const Skeleton sk = test::world_aligned_skeleton();
  GenerateRequest req;
  req.frames = 5;
  const Clip c = interpolate_request(sk, req);
  ASSERT_EQ(c.num_frames, 5);
  ASSERT_EQ(c.rotations.size(), 5u * sk.num_joints());
  for (const Quat& q : c.rotations) EXPECT_NEAR(std::abs(q.w), 1.0f, 1e-6);
}

}  // namespace

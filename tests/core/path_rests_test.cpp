// Where a request's path stops, and Lock feet at such a stop: a foot that
// has come down stays, orientation and toes included, while the model's
// leg keeps stepping in place.
#include "model/path_rests.h"

#include <gtest/gtest.h>

#include "clip_fixtures.h"
#include "eval/metrics.h"

using namespace mofa;

namespace {

std::vector<PathPoint> walk_then_hold(int walk, int hold, float cm_per_frame) {
  std::vector<PathPoint> path;
  for (int f = 0; f < walk + hold; ++f) {
    PathPoint p;
    p.frame = f;
    p.z = cm_per_frame * std::min(f, walk);
    path.push_back(p);
  }
  return path;
}

TEST(PathRests, AHeldStretchIsARestAndASlowWalkIsNot) {
  const std::vector<FrameSpan> r = path_rests(walk_then_hold(20, 15, 3.0f));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].first, 20);
  EXPECT_EQ(r[0].last, 34);
  EXPECT_TRUE(path_rests(walk_then_hold(40, 0, 0.5f)).empty());          // 10 cm/s: still walking
  EXPECT_TRUE(path_rests(walk_then_hold(20, kRestFrames - 1, 3.0f)).empty());  // too short to stand
  std::vector<PathPoint> gap = walk_then_hold(20, 15, 3.0f);
  gap.erase(gap.begin() + 27);  // not consecutive: two holds of 7
  EXPECT_TRUE(path_rests(gap).empty());
}

// The left leg swings and the foot rolls all clip long; the model says the
// foot is down only at frames 14-17 and 28-31.
Clip stepping_in_place(int frames) {
  Clip c = test::still_clip(test::world_aligned_skeleton(), frames, 20.0f);
  const Skeleton& sk = c.skeleton;
  for (int f = 0; f < frames; ++f) {
    c.frame_rotations(f)[sk.find("LeftLeg")] = quat_from_axis_angle(Vec3(1, 0, 0), 0.4f);
    c.frame_rotations(f)[sk.find("RightLeg")] = quat_from_axis_angle(Vec3(1, 0, 0), 0.4f);
    c.frame_rotations(f)[sk.find("LeftUpLeg")] = quat_from_axis_angle(Vec3(1, 0, 0), 0.3f * std::sin(0.45f * f));
    c.frame_rotations(f)[sk.find("LeftFoot")] = quat_from_axis_angle(Vec3(1, 0, 0), 0.2f * std::sin(0.9f * f));
    c.root_positions[f] += Vec3(0, -4, 0);
  }
  return c;
}

TEST(PathRests, LockFeetHoldsAFootThatCameDownThroughTheRest) {
  const int frames = 40;
  const Clip c = stepping_in_place(frames);
  const std::vector<int> left = {c.skeleton.find("LeftFoot"), c.skeleton.find("LeftToeBase")};
  const int F = 4;  // left foot, left toe, right foot, right toe
  std::vector<float> prob(frames * F, 0.0f);
  for (int f = 0; f < frames; ++f) {
    const bool down = (f >= 14 && f <= 17) || (f >= 28 && f <= 31);
    prob[f * F + 0] = prob[f * F + 1] = down ? 0.9f : 0.1f;
    prob[f * F + 2] = prob[f * F + 3] = 0.9f;
  }
  std::vector<PathPoint> path = walk_then_hold(10, frames - 10, 0.0f);
  Clip locked, plain;
  std::string error;
  ASSERT_TRUE(lock_request_feet(c, prob, {}, path, true, &locked, &error)) << error;
  ASSERT_TRUE(lock_request_feet(c, prob, {}, {}, true, &plain, &error)) << error;  // no path: no rest
  const Positions held(locked), free(plain);
  // Down at 14, standing as it is 4 frames later from then on: every foot joint still.
  double moved_held = 0, moved_free = 0;
  for (int f = 19; f < frames; ++f) {
    for (int j : left) {
      EXPECT_LT(glm::length(held.at(f, j) - held.at(18, j)), 0.05f) << f << " " << j;
      moved_held += glm::length(held.at(f, j) - held.at(f - 1, j));
      moved_free += glm::length(free.at(f, j) - free.at(f - 1, j));
    }
  }
  EXPECT_GT(moved_free, 10.0);  // without the rest it lifts between the two contacts
  EXPECT_LT(moved_held, 0.1);
  EXPECT_EQ(locked.root_positions, c.root_positions);
}

}  // namespace

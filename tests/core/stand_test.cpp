// Standing where the path stands (model/stand.h): which frames stand, and
// what holding the lower body there does to the feature rows.
#include "model/stand.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "clip/representation.h"
#include "clip_fixtures.h"

using namespace mofa;

namespace {

// Frames 0 .. frames - 1, 5 cm further along +z on each `moving` frame than
// on the one before, still on the others: a rest begins on a walk's last frame.
std::vector<PathPoint> path_of(int frames, const std::vector<FrameSpan>& moving) {
  std::vector<PathPoint> path;
  float z = 0.0f;
  for (int f = 0; f < frames; ++f) {
    for (const FrameSpan& m : moving)
      if (f >= m.first && f <= m.last) z += 5.0f;
    PathPoint p;
    p.frame = f;
    p.z = z;
    path.push_back(p);
  }
  return path;
}

void expect_spans(const std::vector<FrameSpan>& got, const std::vector<FrameSpan>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].first, want[i].first) << i;
    EXPECT_EQ(got[i].last, want[i].last) << i;
  }
}

TEST(Stand, AStopStandsAfterASettleAndAHeldPointLetsGoBeforeThePathMovesOn) {
  // Walk to 39, rest 39-99, walk to 139, rest 139-179 to the end.
  const std::vector<PathPoint> path = path_of(180, {{1, 39}, {100, 139}});
  expect_spans(stand_spans(path), {{39 + kSettleFrames, 99 - kSetOffFrames}, {139 + kSettleFrames, 179}});
  // Standing from the first frame, then walking off: no settle before it.
  expect_spans(stand_spans(path_of(80, {{30, 79}})), {{0, 29 - kSetOffFrames}});
  // A hold too short to settle in and set off from leaves nothing.
  EXPECT_TRUE(stand_spans(path_of(80, {{1, 19}, {19 + kSettleFrames + kSetOffFrames, 79}})).empty());
}

// Waypoints: the last one held to the end, the one before 2 s earlier and
// 3 m away; no given frame within kSettleFrames of the stop.
TEST(Stand, AStopAfterAWaypointStandsToo) {
  std::vector<PathPoint> path;
  PathPoint a;
  a.frame = 20;
  path.push_back(a);
  for (int f = 60; f < 100; ++f) {
    PathPoint p;
    p.frame = f;
    p.z = 300.0f;
    path.push_back(p);
  }
  expect_spans(stand_spans(path), {{60 + kSettleFrames, 99}});
  path[0].z = 295.0f;  // the waypoint beside it: no walk into the stop
  EXPECT_TRUE(stand_spans(path).empty());
}

TEST(Stand, AStandingGestureAndALegKeyAreTheModelsToMove) {
  // The root sways 1.5 cm but never travels: a gesture, not a stop.
  std::vector<PathPoint> sway = path_of(100, {});
  for (PathPoint& p : sway) p.x = 1.5f * std::sin(0.2f * p.frame);
  EXPECT_TRUE(stand_spans(sway).empty());
  // A key that poses a leg at frame 80 inside the final stand (54-119)
  // takes kSettleFrames either side of it out.
  const std::vector<PathPoint> path = path_of(120, {{1, 39}});
  expect_spans(stand_spans(path, {80}),
               {{39 + kSettleFrames, 80 - kSettleFrames - 1}, {80 + kSettleFrames + 1, 119}});
  expect_spans(stand_spans(path, {50}), {{50 + kSettleFrames + 1, 119}});
}

TEST(Stand, TheLowerBodyIsHeldTheArmsAndSpineAreNot) {
  const Skeleton sk = test::world_aligned_skeleton();
  int rate = -1;
  const std::vector<int> held = stand_channels(sk, &rate);
  const int t = trajectory_offset(sk.num_joints());
  EXPECT_EQ(rate, t + kTrajHeadingRate);
  auto holds = [&](int c) { return std::find(held.begin(), held.end(), c) != held.end(); };
  for (const char* j : {"Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "RightToeBase"})
    EXPECT_TRUE(holds(sk.find(j) * kRot6Size + 3)) << j;
  for (const char* j : {"Spine", "Head", "LeftArm", "RightHand"}) EXPECT_FALSE(holds(sk.find(j) * kRot6Size)) << j;
  for (int k : {kTrajRootX, kTrajRootY, kTrajRootZ, kTrajHeadingCos, kTrajHeadingSin}) EXPECT_TRUE(holds(t + k));
  EXPECT_FALSE(holds(rate));
}

TEST(Stand, HoldingSetsTheSpansMeanOrItsKnownValueAndLeavesTheRest) {
  // Two joints: channels 0-5 the root block, 6-11 a free joint, 12-17 the trajectory.
  const int T = 10, C = motion_feature_size(2), t = trajectory_offset(2);
  std::vector<float> rows(static_cast<size_t>(T) * C);
  for (int f = 0; f < T; ++f)
    for (int c = 0; c < C; ++c) rows[static_cast<size_t>(f) * C + c] = 0.1f * f + c;
  for (int f = 0; f < T; ++f) {  // a heading turning from 0 to 0.9 rad
    rows[static_cast<size_t>(f) * C + t + kTrajHeadingCos] = std::cos(0.1f * f);
    rows[static_cast<size_t>(f) * C + t + kTrajHeadingSin] = std::sin(0.1f * f);
  }
  const std::vector<float> before = rows;
  std::vector<float> known(rows.size(), 0.0f), mask(rows.size(), 0.0f);
  known[6 * C + t + kTrajRootX] = 42.0f, mask[6 * C + t + kTrajRootX] = 1.0f;  // given on one frame of the span
  std::vector<int> held;
  for (int c = 0; c < 6; ++c) held.push_back(c);
  for (int k : {kTrajRootX, kTrajRootY, kTrajRootZ, kTrajHeadingCos, kTrajHeadingSin}) held.push_back(t + k);
  hold_stand(rows.data(), T, C, {{3, 6}}, held, t + kTrajHeadingRate, known.data(), mask.data());
  auto at = [&](const std::vector<float>& v, int f, int c) { return v[static_cast<size_t>(f) * C + c]; };
  for (int f = 3; f <= 6; ++f) {
    EXPECT_NEAR(at(rows, f, 2), 2.0f + 0.1f * 4.5f, 1e-5f);  // the mean of frames 3-6
    EXPECT_FLOAT_EQ(at(rows, f, t + kTrajRootX), 42.0f);     // the given value wins
    EXPECT_NEAR(std::atan2(at(rows, f, t + kTrajHeadingSin), at(rows, f, t + kTrajHeadingCos)), 0.45f, 1e-5f);
    EXPECT_NEAR(std::hypot(at(rows, f, t + kTrajHeadingSin), at(rows, f, t + kTrajHeadingCos)), 1.0f, 1e-5f);
    EXPECT_EQ(at(rows, f, t + kTrajHeadingRate), 0.0f);
    for (int c = 6; c < 12; ++c) EXPECT_EQ(at(rows, f, c), at(before, f, c));  // a free joint
  }
  for (int f : {0, 1, 2, 7, 8, 9})
    for (int c = 0; c < C; ++c) EXPECT_EQ(at(rows, f, c), at(before, f, c)) << f << " " << c;
}

}  // namespace

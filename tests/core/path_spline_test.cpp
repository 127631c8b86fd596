// The path as the editor draws it (core/path/path_spline.h): the spline
// through clicked points, its headings and pacing, and points traced off a
// clip's root the way `mofa eval --drawn-path` and training draw them.
#include "path/path_spline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "capture_walk.h"
#include "clip/clip_ops.h"
#include "clip/heading.h"
#include "path_fixtures.h"

namespace mofa {
namespace {

TEST(PathSpline, SegmentSpeedsFindAPathFasterThanASprint) {
  std::vector<PathPoint> c(3);
  c[0].frame = 0;
  c[1].frame = 20, c[1].x = 300.0f, c[1].z = 400.0f;   // 5 m in 1 s at 20 fps
  c[2].frame = 21, c[2].x = 300.0f, c[2].z = 1900.0f;  // 15 m in one frame: 300 m/s
  const std::vector<float> v = segment_speeds(c, 20.0f);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0], 5.0f, 1e-4f);
  EXPECT_NEAR(v[1], 300.0f, 1e-2f);
  EXPECT_LT(v[0], kSprintMetresPerSecond);
  EXPECT_GT(v[1], kSprintMetresPerSecond);
  EXPECT_TRUE(segment_speeds({c[0]}, 20.0f).empty());
}

TEST(PathSpline, DensePathPassesThroughItsPointsOnTheirFrames) {
  std::vector<PathPoint> c(4);
  const int frames[] = {0, 10, 30, 40};
  const float xs[] = {0, 100, 100, 0}, zs[] = {0, 0, 200, 200};
  for (int i = 0; i < 4; ++i) c[i].frame = frames[i], c[i].x = xs[i], c[i].z = zs[i];
  c[2].has_heading = true;
  c[2].heading = 1.0f;
  const std::vector<PathPoint> d = dense_path(c);
  ASSERT_EQ(d.size(), 41u);
  for (int f = 0; f <= 40; ++f) EXPECT_EQ(d[f].frame, f);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(d[frames[i]].x, xs[i]);
    EXPECT_FLOAT_EQ(d[frames[i]].z, zs[i]);
  }
  EXPECT_FLOAT_EQ(d[30].heading, 1.0f);  // the override, on its own frame
  // Between two points the curve moves on steadily (no doubling back) and
  // stays near the polygon.
  for (int f = 11; f < 30; ++f) {
    EXPECT_GE(d[f].z, d[f - 1].z - 1e-3f);
    EXPECT_GT(d[f].x, 80.0f);
    EXPECT_LT(d[f].x, 130.0f);
  }
  EXPECT_EQ(dense_path({c[0]}).size(), 1u);
}

using test::kPi;
using test::straight_x;

TEST(PathSpline, DensePathFacesAlongItsDirectionOfTravel) {
  const std::vector<PathPoint> d = dense_path(straight_x());
  for (const PathPoint& p : d) {
    ASSERT_TRUE(p.has_heading) << p.frame;
    EXPECT_NEAR(p.heading, kPi / 2, 1e-4f) << p.frame;  // +X is heading pi/2 (0 faces +Z)
  }
  // A turn to +Z: the heading goes from pi/2 to 0.
  std::vector<PathPoint> c = {straight_x()[0], straight_x()[2]};
  PathPoint up = c[1];
  up.frame = 40, up.z = 150.0f;
  c.push_back(up);
  const std::vector<PathPoint> turn = dense_path(c);
  EXPECT_NEAR(turn.front().heading, kPi / 2, 0.3f);  // the spline bows a little before the turn
  EXPECT_NEAR(turn.back().heading, 0.0f, 0.3f);
  // Standing still: frames keep the last direction of travel.
  std::vector<PathPoint> stop = straight_x();
  stop[4].x = stop[3].x;
  const std::vector<PathPoint> s = dense_path(stop);
  EXPECT_NEAR(s.back().heading, kPi / 2, 1e-3f);
  // Never moving: no heading but the overrides.
  std::vector<PathPoint> still(2);
  still[1].frame = 10;
  for (const PathPoint& p : dense_path(still)) EXPECT_FALSE(p.has_heading);
}

TEST(PathSpline, RequestPathHoldsTheLastPointToTheEnd) {
  const std::vector<PathPoint> c = straight_x();  // frames 0..40
  const std::vector<PathPoint> spline = request_path(c, false, true, 60);
  ASSERT_EQ(spline.size(), 60u);
  EXPECT_TRUE(spline[40].has_heading);
  for (int f = 41; f < 60; ++f) {
    EXPECT_EQ(spline[f].frame, f);
    EXPECT_FLOAT_EQ(spline[f].x, 200.0f);
    EXPECT_TRUE(spline[f].has_heading);  // standing where it arrived, facing on: no turning on the spot
    EXPECT_FLOAT_EQ(spline[f].heading, spline[40].heading);
  }
  EXPECT_EQ(request_path(c, false, false, 60).size(), 41u);
  const std::vector<PathPoint> points = request_path(c, true, false, 60);
  ASSERT_EQ(points.size(), c.size());
  EXPECT_EQ(points[2], c[2]);
}

TEST(PathSpline, PointsTracedOffACaptureFollowItsRootAndMarkAStrafe) {
  Clip walk = resample(test::capture_walk(), 20.0f);
  canonicalize(&walk);
  const std::vector<PathPoint> c = control_points_from_clip(walk, 20.0f, walk.num_frames, 20);
  ASSERT_GE(c.size(), 3u);
  EXPECT_EQ(c.front().frame, 0);
  EXPECT_EQ(c.back().frame, walk.num_frames - 1);
  for (const PathPoint& p : c) {
    EXPECT_FLOAT_EQ(p.x, walk.root_positions[p.frame].x);
    EXPECT_FLOAT_EQ(p.z, walk.root_positions[p.frame].z);
    EXPECT_FALSE(p.has_heading);  // a forward walk faces along its path
  }
  // Turned 90 degrees on the spot every frame, the same root path is a
  // strafe: past the threshold each point carries the captured heading.
  Clip strafe = walk;
  for (int f = 0; f < strafe.num_frames; ++f)
    strafe.frame_rotations(f)[0] = quat_from_yaw(1.5708f) * strafe.frame_rotations(f)[0];
  const std::vector<PathPoint> marked = control_points_from_clip(strafe, 20.0f, strafe.num_frames, 20, 45.0f);
  const std::vector<float> headings = clip_headings(strafe);
  int overrides = 0;
  for (const PathPoint& p : marked) {
    if (!p.has_heading) continue;
    ++overrides;
    EXPECT_NEAR(wrap_angle(p.heading - headings[p.frame]), 0.0f, 1e-4f);
  }
  EXPECT_GE(overrides, static_cast<int>(marked.size()) - 1);
  EXPECT_EQ(control_points_from_clip(walk, 20.0f, walk.num_frames, 20, 45.0f), c);  // the walk: none
}

}  // namespace
}  // namespace mofa

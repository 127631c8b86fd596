// GenerateRequest: validation messages, evenly spread keyframes and the
// request that re-creates a clip.
#include "model/generate_request.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "clip/heading.h"
#include "clip_fixtures.h"

namespace mofa {
namespace {

GenerateRequest good_request(const Skeleton& s) {
  GenerateRequest r;
  r.frames = 60;
  Keyframe k;
  k.frame = 10;
  k.local_rotations.assign(s.num_joints(), Quat(1, 0, 0, 0));
  k.root_position = Vec3(0, 90, 0);
  r.keyframes = {k};
  r.path = {{0, 0.0f, 0.0f}, {59, 10.0f, 200.0f}};
  return r;
}

TEST(GenerateRequest, ValidRequestPasses) {
  const Skeleton s = test::world_aligned_skeleton();
  std::string error;
  EXPECT_TRUE(validate_generate_request(good_request(s), s, 120, &error)) << error;
}

TEST(GenerateRequest, EachProblemHasItsMessage) {
  const Skeleton s = test::world_aligned_skeleton();
  struct Case {
    std::function<void(GenerateRequest&)> edit;
    const char* expect;
  };
  const float nan = std::nanf("");
  const Case cases[] = {
      {[](GenerateRequest& r) { r.frames = 0; }, "frames: 0 out of range [1, 120]"},
      {[](GenerateRequest& r) { r.frames = 121; }, "frames: 121 out of range [1, 120]"},
      {[](GenerateRequest& r) { r.steps = 0; }, "steps: 0 out of range [1, 1000]"},
      {[](GenerateRequest& r) { r.candidates = 0; }, "candidates: 0 out of range [1, 16]"},
      {[](GenerateRequest& r) { r.candidates = 17; }, "candidates: 17 out of range [1, 16]"},
      {[](GenerateRequest& r) { r.sampler = "euler"; }, "sampler: unknown name 'euler' (dpmpp, ddim, ddpm)"},
      {[](GenerateRequest& r) { r.keyframes[0].frame = 60; }, "keyframes[0].frame: 60 out of range [0, 60)"},
      {[](GenerateRequest& r) { r.keyframes[0].frame = -1; }, "keyframes[0].frame: -1 out of range"},
      {[](GenerateRequest& r) { r.keyframes.push_back(r.keyframes[0]); },
       "keyframes[1].frame: a second keyframe at frame 10"},
      {[](GenerateRequest& r) { r.keyframes[0].local_rotations.pop_back(); },
       "keyframes[0].local_rotations: 20 rotations, the model's skeleton has 21 joints"},
      {[&](GenerateRequest& r) { r.keyframes[0].local_rotations[3] = Quat(nan, 0, 0, 0); },
       "keyframes[0].local_rotations[3] (LeftFoot): not a finite non-zero quaternion"},
      {[](GenerateRequest& r) { r.keyframes[0].local_rotations[2] = Quat(0, 0, 0, 0); },
       "keyframes[0].local_rotations[2] (LeftLeg)"},
      {[&](GenerateRequest& r) { r.keyframes[0].root_position.y = nan; },
       "keyframes[0].root_position: not finite"},
      {[](GenerateRequest& r) { r.path[1].frame = 99; }, "path[1].frame: 99 out of range [0, 60)"},
      {[](GenerateRequest& r) { r.path[1].frame = 0; }, "path[1].frame: a second path point at frame 0"},
      {[&](GenerateRequest& r) { r.path[0].x = nan; }, "path[0]: x and z must be finite"},
      {[&](GenerateRequest& r) { r.path[0].has_heading = true, r.path[0].heading = nan; },
       "path[0].heading: not finite"},
      // The editor refused these; `mofa sample` and Blender's route sampled them.
      {[](GenerateRequest& r) { r.path[1].x = 1e9f; }, "path[1].x: 1e+09 cm is more than 10 km from the origin"},
      {[](GenerateRequest& r) { r.path[0].has_height = true, r.path[0].y = -2e6f; },
       "path[0].y: -2e+06 cm is more than 10 km from the origin"},
  };
  for (const Case& c : cases) {
    GenerateRequest r = good_request(s);
    c.edit(r);
    std::string error;
    EXPECT_FALSE(validate_generate_request(r, s, 120, &error)) << c.expect;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "got: " << error << "\nwanted: " << c.expect;
  }
  // A missing root is not checked, whatever is in it.
  GenerateRequest r = good_request(s);
  r.keyframes[0].has_root = false;
  r.keyframes[0].root_position.x = nan;
  std::string error;
  EXPECT_TRUE(validate_generate_request(r, s, 120, &error)) << error;
}

TEST(GenerateRequest, EvenlySpreadFrames) {
  EXPECT_EQ(evenly_spread_frames(120, 5), (std::vector<int>{0, 30, 60, 89, 119}));
  EXPECT_EQ(evenly_spread_frames(120, 2), (std::vector<int>{0, 119}));
  EXPECT_EQ(evenly_spread_frames(120, 1), (std::vector<int>{59}));
  EXPECT_EQ(evenly_spread_frames(7, 7), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(evenly_spread_frames(120, 0).empty());
  EXPECT_EQ(evenly_spread_frames(1, 1), (std::vector<int>{0}));
}

TEST(GenerateRequest, FromClipTakesEveryRootAndSpreadPoses) {
  const Skeleton s = test::world_aligned_skeleton();
  const Clip clip = test::random_clip(s, 40, 3);
  const GenerateRequest r = request_from_clip(clip, 3);
  std::string error;
  ASSERT_TRUE(validate_generate_request(r, s, 120, &error)) << error;
  EXPECT_EQ(r.frames, 40);
  ASSERT_EQ(r.path.size(), 40u);
  const std::vector<float> h = clip_headings(clip);
  for (int f = 0; f < 40; ++f) {
    const PathPoint& p = r.path[f];
    EXPECT_EQ(p.frame, f);
    EXPECT_EQ(p.x, clip.root_positions[f].x);
    EXPECT_EQ(p.z, clip.root_positions[f].z);
    EXPECT_TRUE(p.has_height && p.has_heading);
    EXPECT_EQ(p.y, clip.root_positions[f].y);
    EXPECT_EQ(p.heading, h[f]);
  }
  ASSERT_EQ(r.keyframes.size(), 3u);
  const int frames[] = {0, 20, 39};
  for (int i = 0; i < 3; ++i) {
    const Keyframe& k = r.keyframes[i];
    EXPECT_EQ(k.frame, frames[i]);
    EXPECT_TRUE(k.has_root);
    EXPECT_EQ(k.root_position, clip.root_positions[k.frame]);
    for (int j = 0; j < s.num_joints(); ++j)
      EXPECT_EQ(k.local_rotations[j], clip.frame_rotations(k.frame)[j]);
  }
}

}  // namespace
}  // namespace mofa

#include "document/edits.h"

#include <gtest/gtest.h>

#include "../core/path_fixtures.h"
#include "clip/heading.h"
#include "editor_fixtures.h"

namespace mofa {
namespace {

std::vector<int> key_frames(const DocumentData& d) {
  std::vector<int> f;
  for (const Keyframe& k : d.keys) f.push_back(k.frame);
  return f;
}

TEST(Edits, KeysStaySortedAndUnique) {
  DocumentData d = test::keys_document();  // keys at 0, 30, 60, 90
  Keyframe k = d.keys[1];
  k.frame = 45;
  ASSERT_TRUE(set_key(&d, k));
  EXPECT_EQ(key_frames(d), (std::vector<int>{0, 30, 45, 60, 90}));
  k.root_position.x = 123.0f;
  ASSERT_TRUE(set_key(&d, k));  // replaces
  EXPECT_EQ(d.keys.size(), 5u);
  EXPECT_EQ(d.key_at(45)->root_position.x, 123.0f);
  ASSERT_TRUE(move_key(&d, 45, 100));
  EXPECT_EQ(key_frames(d), (std::vector<int>{0, 30, 60, 90, 100}));
  EXPECT_FALSE(move_key(&d, 100, 90));   // taken
  EXPECT_FALSE(move_key(&d, 100, 120));  // outside the 120-frame clip
  EXPECT_FALSE(move_key(&d, 7, 8));      // nothing there
  ASSERT_TRUE(delete_key(&d, 30));
  EXPECT_FALSE(delete_key(&d, 30));
  EXPECT_EQ(key_frames(d), (std::vector<int>{0, 60, 90, 100}));
  k.local_rotations.pop_back();
  EXPECT_FALSE(set_key(&d, k));  // wrong joint count
  std::string error;
  EXPECT_TRUE(validate_document(d, &error)) << error;
}

TEST(Edits, PathPoints) {
  DocumentData d = test::keys_document();
  PathPoint p;
  for (int f : {40, 0, 80}) {
    p.frame = f;
    p.x = static_cast<float>(f);
    ASSERT_TRUE(set_path_point(&d, p));
  }
  ASSERT_EQ(d.path.size(), 3u);
  EXPECT_EQ(d.path[0].frame, 0);
  EXPECT_EQ(d.path[2].frame, 80);
  ASSERT_TRUE(move_path_point(&d, 40, 5.0f, 6.0f));
  EXPECT_EQ(d.path[1].x, 5.0f);
  EXPECT_EQ(d.path[1].z, 6.0f);
  EXPECT_FALSE(move_path_point(&d, 41, 0, 0));
  ASSERT_TRUE(delete_path_point(&d, 40));
  EXPECT_EQ(d.path.size(), 2u);
  p.frame = 200;
  EXPECT_FALSE(set_path_point(&d, p));
}

// A reference clip's root path becomes the document's: a point every 10
// frames and at its end (walk.bvh: 60 frames at 30 fps = frames 0..39 at
// 20), each where the root is at that moment.
TEST(Edits, PathFromAClipFollowsItsRoot) {
  DocumentData d = test::keys_document();
  const auto walk = test::walk_clip();
  d.settings.frames = 120;
  ASSERT_TRUE(path_from_clip(&d, *walk, 10));
  std::vector<int> frames;
  for (const PathPoint& p : d.path) frames.push_back(p.frame);
  EXPECT_EQ(frames, (std::vector<int>{0, 10, 20, 30, 39}));
  for (const PathPoint& p : d.path) {
    const float at = p.frame / 20.0f * walk->fps;
    const int a = static_cast<int>(at);
    const Vec3 want = glm::mix(walk->root_positions[a], walk->root_positions[std::min(a + 1, walk->num_frames - 1)],
                               at - a);
    EXPECT_NEAR(p.x, want.x, 1e-3f) << p.frame;
    EXPECT_NEAR(p.z, want.z, 1e-3f) << p.frame;
    EXPECT_FALSE(p.has_heading);
  }
  std::string error;
  EXPECT_TRUE(validate_document(d, &error)) << error;
  // A document shorter than the clip keeps its path inside its frames.
  d.settings.frames = 25;
  ASSERT_TRUE(path_from_clip(&d, *walk, 10));
  EXPECT_EQ(d.path.back().frame, 24);
  EXPECT_FALSE(path_from_clip(&d, Clip{}, 10));
}

using test::kPi;
using test::straight_x;

TEST(Edits, HeadingOverridesStrafeAndBlendToTheNeighbours) {
  DocumentData doc = test::keys_document();
  doc.path = straight_x();
  ASSERT_TRUE(set_point_heading(&doc, 20, true, -kPi / 2));  // strafe left at frame 20
  EXPECT_NEAR(doc.path[2].heading, 0.0f, 1e-4f);             // faces +Z while moving +X: +X is its left
  const std::vector<PathPoint> d = dense_path(doc.path);
  EXPECT_NEAR(d[20].heading, 0.0f, 1e-4f);
  EXPECT_NEAR(d[15].heading, kPi / 4, 1e-4f);  // half way from the neighbour's 0 offset
  EXPECT_NEAR(d[10].heading, kPi / 2, 1e-4f);
  EXPECT_NEAR(d[30].heading, kPi / 2, 1e-4f);
  // Backwards on the last two points: the last segment faces -X.
  ASSERT_TRUE(set_point_heading(&doc, 30, true, kPi));
  ASSERT_TRUE(set_point_heading(&doc, 40, true, kPi));
  for (const PathPoint& p : dense_path(doc.path)) {
    if (p.frame >= 30) {
      EXPECT_NEAR(p.heading, -kPi / 2, 1e-4f) << p.frame;
    }
  }
  // Moving a point keeps its angle to the path: turn the path to +Z at the
  // end and the backwards point still faces against its travel.
  ASSERT_TRUE(move_path_point(&doc, 40, 150.0f, 200.0f));
  float along = 0.0f;
  ASSERT_TRUE(path_direction(doc.path, 40, &along));
  EXPECT_NEAR(std::fabs(wrap_angle(doc.path[4].heading - along)), kPi, 1e-4f);
  // Clearing the override returns to the path's direction.
  ASSERT_TRUE(set_point_heading(&doc, 20, false, 0.0f));
  ASSERT_TRUE(path_direction(doc.path, 20, &along));
  EXPECT_NEAR(dense_path(doc.path)[20].heading, along, 1e-5f);
  EXPECT_NEAR(along, kPi / 2, 0.05f);  // the moved end point bends the spline here a little
  EXPECT_FALSE(set_point_heading(&doc, 21, true, 0.0f));  // no point there
  // A path standing still has no direction: the angle is the heading, and
  // changing it changes the heading.
  for (PathPoint& p : doc.path) p.x = 0.0f;
  ASSERT_TRUE(set_point_heading(&doc, 20, true, 1.0f));
  EXPECT_FLOAT_EQ(doc.path[2].heading, 1.0f);
  ASSERT_TRUE(set_point_heading(&doc, 20, true, -0.5f));
  EXPECT_FLOAT_EQ(doc.path[2].heading, -0.5f);
}

TEST(Edits, RetimingKeepsThePointsInOrder) {
  DocumentData d = test::keys_document();
  d.path = straight_x();
  ASSERT_TRUE(retime_path_point(&d, 20, 25));
  EXPECT_EQ(d.path[2].frame, 25);
  EXPECT_FALSE(retime_path_point(&d, 25, 30));  // the next point's frame
  EXPECT_FALSE(retime_path_point(&d, 25, 9));   // before the previous point
  EXPECT_FALSE(retime_path_point(&d, 0, -1));   // outside the clip
  // The segment from 25 to 30 lasts 20 frames: the last two points move by 15.
  ASSERT_TRUE(set_segment_frames(&d, 25, 20));
  std::vector<int> frames;
  for (const PathPoint& p : d.path) frames.push_back(p.frame);
  EXPECT_EQ(frames, (std::vector<int>{0, 10, 25, 45, 55}));
  EXPECT_FALSE(set_segment_frames(&d, 55, 5));   // no next point
  EXPECT_FALSE(set_segment_frames(&d, 0, 100));  // the last point would leave the 120-frame clip
  EXPECT_FALSE(set_segment_frames(&d, 0, 0));
  std::string error;
  EXPECT_TRUE(validate_document(d, &error)) << error;
}

TEST(Edits, LockFeetIsAToggleOverTheModelsClip) {
  DocumentData d = test::keys_document();
  d.generated = test::walk_clip();
  EXPECT_TRUE(DocumentSettings{}.lock_feet);  // on in a new document
  d.settings.lock_feet = false;
  std::string error;
  ASSERT_TRUE(relock(&d, &error)) << error;
  EXPECT_FALSE(d.locked);  // off: the clip as it came
  EXPECT_EQ(d.display_clip(), d.generated.get());
  d.settings.lock_feet = true;
  ASSERT_TRUE(relock(&d, &error)) << error;
  ASSERT_TRUE(d.locked);
  EXPECT_EQ(d.display_clip(), d.locked.get());
  EXPECT_EQ(d.locked->num_frames, d.generated->num_frames);
  EXPECT_NE(d.locked->rotations, d.generated->rotations);  // the legs moved
  for (int f = 0; f < d.locked->num_frames; ++f) {  // the root goes where it went, its pelvis sunk at most 10 cm
    const Vec3 sunk = d.generated->root_positions[f] - d.locked->root_positions[f];
    EXPECT_EQ(sunk.x, 0.0f);
    EXPECT_EQ(sunk.z, 0.0f);
    EXPECT_GE(sunk.y, 0.0f);
    EXPECT_LE(sunk.y, 10.001f);
  }
  d.settings.lock_feet = false;
  ASSERT_TRUE(relock(&d, &error)) << error;
  EXPECT_FALSE(d.locked);
  // A rig without feet cannot be locked: an error, and the clip shows as it came.
  d.settings.lock_feet = true;
  Clip legless = *d.generated;
  for (std::string& n : legless.skeleton.names)
    n = "joint" + std::to_string(&n - legless.skeleton.names.data());
  d.generated = std::make_shared<const Clip>(legless);
  EXPECT_FALSE(relock(&d, &error));
  EXPECT_FALSE(d.locked);
  EXPECT_EQ(d.display_clip(), d.generated.get());
}

TEST(Edits, WaypointModeSendsOnlyThePoints) {
  DocumentData d = test::keys_document();
  d.path = straight_x();
  d.path[1].has_heading = true;
  d.path[1].heading = 1.0f;
  d.settings.stand_at_end = false;
  EXPECT_EQ(model_path(d).size(), 41u);
  d.settings.stand_at_end = true;  // then the last point's x, z and heading on to the clip's end
  const std::vector<PathPoint> held = model_path(d);
  ASSERT_EQ(held.size(), static_cast<size_t>(d.settings.frames));
  EXPECT_EQ(held.back().frame, d.settings.frames - 1);
  EXPECT_EQ(held.back().x, d.path.back().x);
  EXPECT_EQ(held.back().z, d.path.back().z);
  EXPECT_TRUE(held.back().has_heading);
  EXPECT_EQ(held.back().heading, held[40].heading);
  d.settings.stand_at_end = false;
  d.settings.path_mode = "waypoints";
  const std::vector<PathPoint> w = model_path(d);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w, d.path);
  EXPECT_FALSE(w[0].has_heading);  // free where not pinned
  std::string error;
  EXPECT_TRUE(validate_document(d, &error)) << error;
  d.settings.path_mode = "zigzag";
  EXPECT_FALSE(validate_document(d, &error));
  EXPECT_NE(error.find("settings.path_mode"), std::string::npos) << error;
}

// A clicked point past the clip's end lengthens the clip (it used to be
// dropped), up to the longest request; then the point is an ordinary one.
TEST(Edits, APointPastTheEndGrowsTheClip) {
  DocumentData d = test::path_document();  // 40 frames
  PathPoint p = d.path.back();
  p.frame = 90, p.x += 100.0f;
  EXPECT_FALSE(set_path_point(&d, p));  // outside the clip as it is
  ASSERT_TRUE(grow_to_fit(&d, p.frame));
  EXPECT_EQ(d.settings.frames, 91);
  ASSERT_TRUE(set_path_point(&d, p));
  ASSERT_TRUE(grow_to_fit(&d, 10));  // inside: nothing changes
  EXPECT_EQ(d.settings.frames, 91);
  EXPECT_FALSE(grow_to_fit(&d, kMaxRequestFrames));
  EXPECT_EQ(d.settings.frames, 91);
  std::string error;
  EXPECT_TRUE(validate_document(d, &error)) << error;
}

// A point a million km away (1e9 cm, typed into x) is refused by name.
TEST(Edits, FarPathPointsAreRefused) {
  DocumentData d = test::path_document();
  d.path[2].x = 1e9f;
  std::string error;
  EXPECT_FALSE(validate_document(d, &error));
  EXPECT_NE(error.find("path[2].x: 1e+09 cm is more than 10 km from the origin"), std::string::npos) << error;
  d.path[2].x = -9.9e5f;  // 9.9 km: allowed
  EXPECT_TRUE(validate_document(d, &error)) << error;
}

}  // namespace
}  // namespace mofa

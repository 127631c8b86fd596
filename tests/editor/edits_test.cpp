#include "document/edits.h"

#include <gtest/gtest.h>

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

TEST(Edits, DensePathPassesThroughItsPointsOnTheirFrames) {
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
  EXPECT_TRUE(d[30].has_heading);
  EXPECT_FALSE(d[31].has_heading);
  // Between two points the curve moves on steadily (no doubling back) and
  // stays near the polygon.
  for (int f = 11; f < 30; ++f) {
    EXPECT_GE(d[f].z, d[f - 1].z - 1e-3f);
    EXPECT_GT(d[f].x, 80.0f);
    EXPECT_LT(d[f].x, 130.0f);
  }
  EXPECT_EQ(dense_path({c[0]}).size(), 1u);
}

}  // namespace
}  // namespace mofa

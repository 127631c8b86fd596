// The pose the editor shows, asked of the document alone (no window).
#include "document/shown_pose.h"

#include <gtest/gtest.h>

#include "document/clip_overlays.h"
#include "document/edits.h"
#include "document/merge_keys.h"
#include "editor_fixtures.h"

namespace mofa {
namespace {

float angle_deg(const Quat& a, const Quat& b) {
  return glm::degrees(2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(a, b)))));
}

TEST(ShownPose, KeysSlerpInBetweenAndHoldOutside) {
  const DocumentData d = test::keys_document();  // keys at 0, 30, 60, 90, no clip
  const auto rest = test::walk_clip();
  const ShownPose at30 = shown_pose(d, *rest, 30.0f, true);
  const ShownPose mid = shown_pose(d, *rest, 45.0f, true);
  const ShownPose after = shown_pose(d, *rest, 110.0f, true);
  for (int j = 0; j < d.rig->num_joints(); ++j) {
    EXPECT_LT(angle_deg(at30.local[j], d.keys[1].local_rotations[j]), 0.01f) << j;
    EXPECT_LT(angle_deg(after.local[j], d.keys[3].local_rotations[j]), 0.01f) << j;
    const Quat half = slerp(d.keys[1].local_rotations[j], d.keys[2].local_rotations[j], 0.5f);
    EXPECT_LT(angle_deg(mid.local[j], half), 0.01f) << j;
  }
  EXPECT_EQ(at30.positions.size(), static_cast<size_t>(d.rig->num_joints()));
  EXPECT_NEAR(glm::length(at30.positions[0] - d.keys[1].root_position), 0.0f, 1e-3f);
}

TEST(ShownPose, PausedOnAKeyShowsTheKeyOverTheClip) {
  DocumentData d = test::path_document();  // walk.bvh as reference, keys at 0 and 20
  const auto rest = test::walk_clip();
  // The reference plays under the key; edit the key so they differ.
  d.keys[1].local_rotations[3] = Quat(glm::angleAxis(1.0f, glm::vec3(1, 0, 0)));
  ASSERT_NE(posed_key(d, 20.2f, false), nullptr);
  EXPECT_EQ(posed_key(d, 20.2f, true), nullptr);  // not while playing
  EXPECT_EQ(posed_key(d, 21.0f, false), nullptr);
  EXPECT_LT(angle_deg(shown_pose(d, *rest, 20.0f, false).local[3], d.keys[1].local_rotations[3]), 0.01f);
  EXPECT_GT(angle_deg(shown_pose(d, *rest, 20.0f, true).local[3], d.keys[1].local_rotations[3]), 1.0f);
}

TEST(ShownPose, ARootlessKeyStandsOnThePath) {
  DocumentData d = test::keys_document();
  const auto rest = test::walk_clip();
  d.keys[1].has_root = false;
  PathPoint p;
  p.frame = 30, p.x = 250.0f, p.z = -80.0f;
  ASSERT_TRUE(set_path_point(&d, p));
  const Vec3 at = standing_at(*rest, model_path(d), 30);
  EXPECT_FLOAT_EQ(at.x, 250.0f);
  EXPECT_FLOAT_EQ(at.z, -80.0f);
  EXPECT_GT(at.y, 50.0f);  // the rig's standing pelvis height, cm
  EXPECT_NEAR(glm::length(shown_pose(d, *rest, 30.0f, true).root - at), 0.0f, 1e-3f);
}

TEST(Edits, ShorterClipDropsKeysAndPointsPastItsEnd) {
  DocumentData d = test::path_document();  // 40 frames, keys at 0 and 20, points to 39
  DocumentSettings s = d.settings;
  s.frames = 20;
  set_settings(&d, s);
  EXPECT_EQ(d.settings.frames, 20);
  ASSERT_EQ(d.keys.size(), 1u);
  EXPECT_EQ(d.keys[0].frame, 0);
  for (const PathPoint& p : d.path) EXPECT_LT(p.frame, 20);
  std::string error;
  EXPECT_TRUE(validate_document(d, &error)) << error;
}

TEST(ClipOverlays, MeasuredAgainOnlyWhenTheClipKeysOrPathChange) {
  DocumentData d = test::path_document();
  d.settings.fps = d.reference->fps;  // keys are measured on a clip at the document's rate
  ClipOverlays overlays;
  const ClipMetrics* m = overlays.metrics(d);
  ASSERT_NE(m, nullptr);
  const double first = m->kmpjpe_cm;
  d.keys[1].local_rotations[3] = Quat(glm::angleAxis(1.0f, glm::vec3(1, 0, 0)));
  EXPECT_NE(overlays.metrics(d)->kmpjpe_cm, first);  // the key changed
  EXPECT_NE(overlays.contacts(d), nullptr);
  d.reference.reset();
  EXPECT_EQ(overlays.metrics(d), nullptr);
  EXPECT_EQ(overlays.contacts(d), nullptr);
}

TEST(MergeKeys, KindsNeverCollide) {
  // The old magic numbers: a timeline drag late in a session reached a joint field's key.
  EXPECT_NE(merge_key(MergeKind::kTimelineDrag, 0x200000), merge_key(MergeKind::kJointField, 0));
  EXPECT_NE(merge_key(MergeKind::kSettingsField, 3), merge_key(MergeKind::kPathField, 3));
  EXPECT_NE(merge_key(MergeKind::kSettingsField, 0), 0u);  // 0 means "never merge"
}

}  // namespace
}  // namespace mofa

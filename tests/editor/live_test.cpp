// Live mode's document side: what differs between two states of the inputs,
// and the preview that joins its edit's undo step.
#include <gtest/gtest.h>

#include "document/document.h"
#include "document/document_request.h"
#include "document/edits.h"
#include "editor_fixtures.h"

namespace mofa {
namespace {

TEST(LiveInputs, AMovedPointChangesItsNeighbourhoodOnly) {
  const DocumentData before = test::long_path_document();  // 600 frames, a point every 60
  DocumentData after = before;
  const PathPoint& p = before.path[5];
  ASSERT_TRUE(move_path_point(&after, p.frame, p.x + 20.0f, p.z));
  int first = -1, last = -1;
  ASSERT_TRUE(changed_frames(before, after, &first, &last));
  EXPECT_LE(first, p.frame);
  EXPECT_GE(last, p.frame);
  EXPECT_GE(first, before.path[3].frame) << first;  // the spline reaches a segment or two either side
  EXPECT_LE(last, before.path[7].frame) << last;
  EXPECT_FALSE(same_inputs(before, after));
  EXPECT_FALSE(changed_frames(before, before, &first, &last));
  DocumentData locked = before;
  locked.settings.lock_feet = !locked.settings.lock_feet;
  EXPECT_TRUE(same_inputs(before, locked));  // Lock feet changes what is shown, not what is generated
  DocumentData seeded = before;
  seeded.settings.seed += 1;
  ASSERT_TRUE(changed_frames(before, seeded, &first, &last));
  EXPECT_EQ(first, 0);
  EXPECT_EQ(last, before.settings.frames - 1);
}

TEST(LiveInputs, AnEditedKeyChangesItsFrame) {
  const DocumentData before = test::keys_document();  // keys at 0, 30, 60, 90
  DocumentData after = before;
  after.keys[2].local_rotations[4] = Quat(glm::angleAxis(0.5f, glm::vec3(0, 0, 1)));
  int first = -1, last = -1;
  ASSERT_TRUE(changed_frames(before, after, &first, &last));
  EXPECT_EQ(first, 60);
  EXPECT_EQ(last, 60);
}

TEST(LiveDocument, APreviewJoinsItsEditsUndoStep) {
  Document doc(test::path_document());
  const DocumentData start = doc.data();
  DocumentData next = start;
  ASSERT_TRUE(move_path_point(&next, next.path[2].frame, next.path[2].x + 30.0f, next.path[2].z));
  ASSERT_TRUE(doc.apply("Move path point", next, 42));
  EXPECT_TRUE(doc.gesture_open());
  DocumentData preview = doc.data();
  preview.generated = preview.reference;  // stands in for the live clip
  ASSERT_TRUE(doc.amend(preview));
  EXPECT_TRUE(doc.gesture_open());  // the drag goes on: its next edit still merges
  ASSERT_TRUE(doc.apply("Move path point", doc.data(), 42));
  doc.seal();
  EXPECT_FALSE(doc.gesture_open());
  ASSERT_TRUE(doc.can_undo());
  EXPECT_EQ(doc.undo_label(), "Move path point");
  doc.undo();
  EXPECT_TRUE(same_inputs(doc.data(), start));
  EXPECT_EQ(doc.data().generated, start.generated);  // the preview went with its edit
  EXPECT_FALSE(doc.can_undo());
  doc.redo();
  EXPECT_EQ(doc.data().generated, preview.generated);
  DocumentData bad = doc.data();
  bad.settings.frames = 0;
  std::string error;
  EXPECT_FALSE(doc.amend(bad, &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace mofa

#include "document/document.h"

#include <gtest/gtest.h>

#include "editor_fixtures.h"

namespace mofa {
namespace {

DocumentData with_seed(DocumentData d, uint64_t seed) {
  d.settings.seed = seed;
  return d;
}

TEST(Document, UndoRedoWalkTheHistory) {
  Document doc(test::keys_document());
  EXPECT_FALSE(doc.can_undo());
  ASSERT_TRUE(doc.apply("seed 2", with_seed(doc.data(), 2)));
  ASSERT_TRUE(doc.apply("seed 3", with_seed(doc.data(), 3)));
  EXPECT_EQ(doc.undo_label(), "seed 3");
  doc.undo();
  EXPECT_EQ(doc.data().settings.seed, 2u);
  doc.undo();
  EXPECT_EQ(doc.data().settings.seed, 1u);
  EXPECT_FALSE(doc.can_undo());
  doc.redo();
  doc.redo();
  EXPECT_EQ(doc.data().settings.seed, 3u);
  EXPECT_FALSE(doc.can_redo());
  // A new edit after an undo drops the redo branch.
  doc.undo();
  ASSERT_TRUE(doc.apply("seed 9", with_seed(doc.data(), 9)));
  EXPECT_FALSE(doc.can_redo());
}

TEST(Document, ADragIsOneUndoStep) {
  Document doc(test::keys_document());
  for (uint64_t s = 2; s <= 20; ++s) ASSERT_TRUE(doc.apply("drag seed", with_seed(doc.data(), s), 42));
  doc.seal();
  ASSERT_TRUE(doc.apply("drag seed", with_seed(doc.data(), 30), 42));  // a new gesture: a new step
  doc.undo();
  EXPECT_EQ(doc.data().settings.seed, 20u);
  doc.undo();
  EXPECT_EQ(doc.data().settings.seed, 1u);
  EXPECT_FALSE(doc.can_undo());
}

TEST(Document, DifferentMergeKeysDoNotCoalesce) {
  Document doc(test::keys_document());
  ASSERT_TRUE(doc.apply("a", with_seed(doc.data(), 2), 1));
  ASSERT_TRUE(doc.apply("b", with_seed(doc.data(), 3), 2));
  doc.undo();
  EXPECT_EQ(doc.data().settings.seed, 2u);
}

TEST(Document, DirtyFollowsTheSavedState) {
  Document doc(test::keys_document());
  EXPECT_FALSE(doc.dirty());
  ASSERT_TRUE(doc.apply("seed", with_seed(doc.data(), 2)));
  EXPECT_TRUE(doc.dirty());
  doc.mark_saved();
  EXPECT_FALSE(doc.dirty());
  doc.undo();
  EXPECT_TRUE(doc.dirty());  // differs from what is on disk
  doc.redo();
  EXPECT_FALSE(doc.dirty());  // back to the saved state
}

TEST(Document, AnInvalidEditChangesNothing) {
  Document doc(test::keys_document());
  DocumentData bad = doc.data();
  bad.keys[2].local_rotations.pop_back();
  std::string error;
  EXPECT_FALSE(doc.apply("break", bad, 0, &error));
  EXPECT_NE(error.find("keys[2].rotations"), std::string::npos) << error;
  EXPECT_FALSE(doc.can_undo());
  EXPECT_EQ(doc.data().keys[2].local_rotations.size(), 21u);
  bad = doc.data();
  bad.keys[1].frame = bad.keys[0].frame;
  EXPECT_FALSE(doc.apply("break", bad, 0, &error));
  EXPECT_NE(error.find("keys[1].frame"), std::string::npos) << error;
  bad = doc.data();
  bad.settings.sampler = "euler";
  EXPECT_FALSE(doc.apply("break", bad, 0, &error));
  EXPECT_NE(error.find("settings.sampler"), std::string::npos) << error;
}

TEST(Document, HistoryIsBounded) {
  Document doc(test::keys_document());
  for (uint64_t s = 0; s < Document::kMaxUndo + 20; ++s) ASSERT_TRUE(doc.apply("s", with_seed(doc.data(), s + 2)));
  size_t n = 0;
  while (doc.can_undo()) doc.undo(), ++n;
  EXPECT_EQ(n, Document::kMaxUndo);
}

}  // namespace
}  // namespace mofa

namespace mofa {
namespace {

// A reference clip of another skeleton is retargeted onto the rig, so its
// poses can be keys; one whose joints match nothing is shown as it is.
TEST(ReferenceClip, AForeignSkeletonIsRetargetedOntoTheRig) {
  const DocumentData d = test::keys_document();
  Clip c;
  std::string note, error;
  ASSERT_TRUE(load_reference_clip(std::string(MOFA_TEST_DATA) + "/rigs/walk_cmu.bvh", *d.rig, &c, &note, &error))
      << error;
  std::string why;
  EXPECT_TRUE(same_joints(c.skeleton, *d.rig, &why)) << why;
  EXPECT_NE(note.find("31-joint skeleton retargeted"), std::string::npos) << note;
  EXPECT_EQ(c.num_frames, 60);

  ASSERT_TRUE(load_reference_clip(std::string(MOFA_TEST_DATA) + "/bvh_good/plain.bvh", *d.rig, &c, &note, &error))
      << error;
  EXPECT_FALSE(same_joints(c.skeleton, *d.rig, &why));
  EXPECT_NE(note.find("cannot be keys"), std::string::npos) << note;
  ASSERT_TRUE(load_reference_clip(test::editor_data("walk.bvh"), *d.rig, &c, &note, &error)) << error;
  EXPECT_TRUE(note.empty()) << note;  // the rig's own skeleton: as it is
  EXPECT_FALSE(load_reference_clip("/no/such.bvh", *d.rig, &c, &note, &error));
  EXPECT_NE(error.find("/no/such.bvh"), std::string::npos);
}

}  // namespace
}  // namespace mofa

#include "document/recovery.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "editor_fixtures.h"
#include "prefs.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class RecoveryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mofa_state_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    setenv("MOFA_STATE_DIR", dir_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("MOFA_STATE_DIR");
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(RecoveryTest, WrittenDocumentComesBack) {
  Recovery r;
  std::string error;
  EXPECT_FALSE(read_recovery(&r, &error));
  EXPECT_TRUE(error.empty());
  const DocumentData d = test::path_document();
  ASSERT_TRUE(write_recovery(d, {}, "/projects/shot.json", &error)) << error;
  ASSERT_TRUE(read_recovery(&r, &error)) << error;
  EXPECT_EQ(r.original_path, "/projects/shot.json");
  EXPECT_EQ(r.data.path, d.path);
  EXPECT_EQ(r.data.keys.size(), d.keys.size());
  EXPECT_TRUE(r.data.reference);  // the absolute reference path still resolves
  EXPECT_FALSE(r.written_at.empty());
  discard_recovery();
  EXPECT_FALSE(read_recovery(&r, &error));
}

// Recovery restored the chosen clip alone: the other candidates (the ghosts
// and the inspector's choice between them) were lost with the session.
TEST_F(RecoveryTest, EveryCandidateComesBackWithTheChosenOne) {
  DocumentData d = test::path_document();
  const auto walk = test::walk_clip();
  Candidates c;
  for (int i = 0; i < 3; ++i) {
    auto clip = std::make_shared<Clip>(*walk);
    clip->root_positions[0].x += 10.0f * i;  // tell them apart
    c.clips.push_back(clip);
    c.contacts.push_back(std::vector<float>(2 * clip->num_frames, 0.25f * i));
  }
  d.generated = c.clips[1], d.generated_contacts = c.contacts[1];
  std::string error;
  ASSERT_TRUE(write_recovery(d, c, "", &error)) << error;
  Recovery r;
  ASSERT_TRUE(read_recovery(&r, &error)) << error;
  ASSERT_EQ(r.candidates.clips.size(), 3u);
  ASSERT_EQ(r.candidates.contacts, c.contacts);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r.candidates.clips[i]->root_positions, c.clips[i]->root_positions) << i;
  EXPECT_EQ(r.data.generated, r.candidates.clips[1]);  // the chosen one, as the inspector finds it
  // Without a generation there are none.
  ASSERT_TRUE(write_recovery(test::path_document(), {}, "", &error)) << error;
  ASSERT_TRUE(read_recovery(&r, &error)) << error;
  EXPECT_TRUE(r.candidates.clips.empty());
}

TEST_F(RecoveryTest, BrokenFileIsReportedAndKept) {
  fs::create_directories(dir_);
  std::ofstream(recovery_path()) << "{\"original\": \"x\", \"written_at\": \"t\", \"project\": {\"mofa_project\": 2}}";
  Recovery r;
  std::string error;
  EXPECT_FALSE(read_recovery(&r, &error));
  EXPECT_NE(error.find("rig"), std::string::npos) << error;
  EXPECT_TRUE(fs::exists(recovery_path()));
}

TEST_F(RecoveryTest, PrefsRoundTripAndSurviveGarbage) {
  Prefs p;
  p.autosave_seconds = 12;
  for (int i = 0; i < 15; ++i) p.add_recent("/f" + std::to_string(i));
  p.add_recent("/f3");  // moves to the front, no duplicate
  std::string error, warning;
  ASSERT_TRUE(save_prefs(p, &error)) << error;
  const Prefs back = load_prefs(&warning);
  EXPECT_TRUE(warning.empty());
  EXPECT_EQ(back.autosave_seconds, 12);
  ASSERT_EQ(back.recent.size(), Prefs::kMaxRecent);
  EXPECT_EQ(back.recent[0], "/f3");
  std::ofstream(prefs_path()) << "{not json";
  const Prefs fallback = load_prefs(&warning);
  EXPECT_NE(warning.find(prefs_path()), std::string::npos);
  EXPECT_EQ(fallback.autosave_seconds, 30);
}

// Save As of a new document proposed untitled.json in the folder the editor
// was started from (its own build folder); now beside the last file, else home.
TEST(NewDocumentPath, BesideTheRecentFileElseHome) {
  Prefs p;
  const std::string home = fs::temp_directory_path().string();
  EXPECT_EQ(p.new_document_path(home.c_str()), (fs::path(home) / "untitled.json").string());
  p.add_recent(std::string(MOFA_TEST_DATA) + "/editor/path.json");
  EXPECT_EQ(p.new_document_path(home.c_str()),
            (fs::path(MOFA_TEST_DATA) / "editor" / "untitled.json").string());
  p.recent = {"/no/such/folder/x.json"};  // a folder since removed: home
  EXPECT_EQ(p.new_document_path(home.c_str()), (fs::path(home) / "untitled.json").string());
}

}  // namespace
}  // namespace mofa

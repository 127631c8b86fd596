// The editor's writers under a write that fails as on a full disk (see
// tests/core/disk_full.h): project save, autosave's recovery file and the
// preferences keep the previous file byte for byte and name the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "../core/disk_full.h"
#include "document/project_file.h"
#include "document/recovery.h"
#include "editor_fixtures.h"
#include "prefs.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class EditorWriteFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mofa_editor_write_failure_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setenv("MOFA_STATE_DIR", dir_.c_str(), 1);  // recovery.json and prefs.json go here
    doc_ = test::keys_document();
  }
  void TearDown() override {
    unsetenv("MOFA_STATE_DIR");
    fs::remove_all(dir_);
  }
  void expect_kept(const fs::path& p, const std::string& before, bool ok, const std::string& error) {
    EXPECT_FALSE(ok);
    EXPECT_NE(error.find(p.string()), std::string::npos) << error;
    EXPECT_TRUE(test::file_bytes(p) == before) << p << " changed";
    test::expect_no_leftovers(p);
  }

  fs::path dir_;
  DocumentData doc_;
};

TEST_F(EditorWriteFailure, ProjectSave) {
  const fs::path p = dir_ / "p.json";
  std::string error;
  ASSERT_TRUE(save_project(p.string(), doc_, &error)) << error;
  const std::string before = test::file_bytes(p);
  doc_.settings.seed = 77;
  expect_kept(p, before, test::with_file_size_limit(2048, [&] { return save_project(p.string(), doc_, &error); }),
              error);
}

TEST_F(EditorWriteFailure, AutosaveRecoveryFile) {
  const fs::path p = recovery_path();
  std::string error;
  ASSERT_TRUE(write_recovery(doc_, {}, "", &error)) << error;
  const std::string before = test::file_bytes(p);
  doc_.settings.seed = 77;
  expect_kept(p, before, test::with_file_size_limit(2048, [&] { return write_recovery(doc_, {}, "", &error); }), error);
}

TEST_F(EditorWriteFailure, Preferences) {
  Prefs prefs;
  for (int i = 0; i < 10; ++i) prefs.add_recent((dir_ / ("a/long/enough/path/to/a/project/" + std::to_string(i) + ".json")).string());
  const fs::path p = prefs_path();
  std::string error;
  ASSERT_TRUE(save_prefs(prefs, &error)) << error;
  const std::string before = test::file_bytes(p);
  ASSERT_GT(before.size(), 200u);
  prefs.autosave_seconds = 5;
  expect_kept(p, before, test::with_file_size_limit(200, [&] { return save_prefs(prefs, &error); }), error);
}

}  // namespace
}  // namespace mofa

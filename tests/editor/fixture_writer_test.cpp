// Writes the editor's project fixtures (tests/data/editor/*.json) from the
// documents in editor_fixtures.h. Disabled; run it after changing them:
//   build/test_editor --gtest_also_run_disabled_tests --gtest_filter='*WriteProjects'
#include <gtest/gtest.h>

#include "document/project_file.h"
#include "editor_fixtures.h"

namespace mofa {
namespace {

TEST(EditorFixtures, DISABLED_WriteProjects) {
  std::string error;
  ASSERT_TRUE(save_project(test::editor_data("keys.json"), test::keys_document(), &error)) << error;
  ASSERT_TRUE(save_project(test::editor_data("path.json"), test::path_document(), &error)) << error;
  ASSERT_TRUE(save_project(test::editor_data("strafe.json"), test::strafe_document(), &error)) << error;
  ASSERT_TRUE(save_project(test::editor_data("long_path.json"), test::long_path_document(), &error)) << error;
}

}  // namespace
}  // namespace mofa

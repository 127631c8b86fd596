// `mofa export` end to end: usage errors exit 2, unreadable projects and
// unwritable outputs exit 1 naming the file, and what it writes reads back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "bvh/bvh.h"
#include "mofa_cli.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class ExportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mofa_export_cli_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  test::CliRun mofa(const std::string& args) { return test::run_mofa(test::mofa_binary(), args); }
  std::string data(const std::string& name) const { return std::string(MOFA_TEST_DATA) + "/editor/" + name; }
  fs::path dir_;
};

TEST_F(ExportCli, UsageErrorsExitTwo) {
  EXPECT_EQ(mofa("export").status, 2);
  EXPECT_EQ(mofa("export --project " + data("path.json")).status, 2);  // no --out
  EXPECT_EQ(mofa("export --project a.json --out b.glb extra").status, 2);
}

TEST_F(ExportCli, UnreadableProjectsAndUnwritableOutputsExitOneNamingTheFile) {
  const std::string missing = (dir_ / "missing.json").string();
  const test::CliRun a = mofa("export --project '" + missing + "' --out '" + (dir_ / "x.glb").string() + "'");
  EXPECT_EQ(a.status, 1);
  EXPECT_NE(a.output.find(missing), std::string::npos) << a.output;

  const std::string broken = (dir_ / "broken.json").string();
  std::ofstream(broken) << "{\"mofa_project\": 1, ";
  const test::CliRun b = mofa("export --project '" + broken + "' --out '" + (dir_ / "x.glb").string() + "'");
  EXPECT_EQ(b.status, 1);
  EXPECT_NE(b.output.find(broken), std::string::npos) << b.output;

  // keys.json has keys but no clip to export.
  const test::CliRun c =
      mofa("export --project '" + data("keys.json") + "' --out '" + (dir_ / "x.glb").string() + "'");
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.output.find("no generated or reference clip"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.glb"));

  const std::string nowhere = (dir_ / "no" / "such" / "dir" / "x.bvh").string();
  const test::CliRun d = mofa("export --project '" + data("path.json") + "' --out '" + nowhere + "'");
  EXPECT_EQ(d.status, 1);
  EXPECT_NE(d.output.find(nowhere), std::string::npos) << d.output;
}

TEST_F(ExportCli, WritesTheReferenceClipAsGlbAndBvhThatReadBack) {
  Clip reference;
  std::string error;
  ASSERT_TRUE(load_bvh_clip(data("walk.bvh"), &reference, &error)) << error;
  const std::string glb = (dir_ / "walk.glb").string(), bvh = (dir_ / "walk.bvh").string();
  for (const std::string& out : {glb, bvh}) {
    const test::CliRun r = mofa("export --project '" + data("path.json") + "' --out '" + out + "'");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("reference clip"), std::string::npos) << r.output;
  }
  std::ifstream in(glb, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "glTF");
  Clip back;
  ASSERT_TRUE(load_bvh_clip(bvh, &back, &error)) << error;
  EXPECT_EQ(back.num_frames, reference.num_frames);
  EXPECT_EQ(back.num_joints(), reference.num_joints());
}

}  // namespace
}  // namespace mofa

// `mofa bvh check` and `mofa bvh convert` end to end: every good fixture
// checks, every bad one fails with FILE:LINE, and a conversion checks again.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "mofa_cli.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

test::CliRun mofa(const std::string& args) { return test::run_mofa(test::mofa_binary(), args); }

// Six fixtures of a folder, evenly spread over its sorted names: each mofa
// start costs about a second (the parser itself is tested file by file in
// tests/core/bvh_test.cpp).
std::vector<fs::path> fixtures(const char* dir) {
  std::vector<fs::path> all, out;
  for (const auto& e : fs::directory_iterator(std::string(MOFA_TEST_DATA) + "/" + dir))
    if (e.path().extension() == ".bvh") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  const size_t n = std::min<size_t>(6, all.size());
  for (size_t i = 0; i < n; ++i) out.push_back(all[i * all.size() / n]);
  return out;
}

TEST(BvhCli, CheckPassesGoodFilesAndNamesTheLineOfBadOnes) {
  const std::vector<fs::path> good = fixtures("bvh_good"), bad = fixtures("bvh_bad");
  ASSERT_EQ(good.size(), 6u);
  ASSERT_EQ(bad.size(), 6u);
  for (const fs::path& p : good) {
    const test::CliRun r = mofa("bvh check '" + p.string() + "'");
    EXPECT_EQ(r.status, 0) << p << ": " << r.output;
    EXPECT_NE(r.output.find(" joints, "), std::string::npos) << r.output;
  }
  for (const fs::path& p : bad) {
    const test::CliRun r = mofa("bvh check '" + p.string() + "'");
    EXPECT_EQ(r.status, 1) << p << ": " << r.output;
    EXPECT_EQ(r.output.rfind(p.string() + ":", 0), 0u) << r.output;  // FILE:LINE: message
  }
  EXPECT_EQ(mofa("bvh check").status, 2);
  EXPECT_EQ(mofa("bvh check a.bvh b.bvh").status, 2);
  const test::CliRun missing = mofa("bvh check /nonexistent/x.bvh");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("/nonexistent/x.bvh"), std::string::npos) << missing.output;
}

TEST(BvhCli, ConvertWritesAFileThatChecks) {
  const fs::path dir = fs::temp_directory_path() / ("mofa_bvh_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string in = std::string(MOFA_TEST_DATA) + "/editor/walk.bvh",
                    out = (dir / "walk20.bvh").string();
  const test::CliRun c = mofa("bvh convert '" + in + "' '" + out + "' --fps 20 --canonical");
  ASSERT_EQ(c.status, 0) << c.output;
  const test::CliRun r = mofa("bvh check '" + out + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("20 fps"), std::string::npos) << r.output;
  const test::CliRun bad = mofa("bvh convert '" + in + "' '" + (dir / "no" / "x.bvh").string() + "'");
  EXPECT_EQ(bad.status, 1) << bad.output;
  // Not a BVH name: a usage error, and nothing written under it.
  const test::CliRun glb = mofa("bvh convert '" + in + "' '" + (dir / "x.glb").string() + "'");
  EXPECT_EQ(glb.status, 2) << glb.output;
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mofa

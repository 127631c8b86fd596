// `mofa data` and `mofa train-encoder` end to end on BVH files of the tiny
// corpus: exit codes, messages that name what is wrong, outputs that read
// back, and a model write that fails (a file-size limit, as a full disk)
// leaving the previous file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../core/disk_full.h"
#include "bvh/bvh.h"
#include "io/model_file.h"
#include "mofa_cli.h"
#include "train_fixtures.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class DataCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mofa_ = test::mofa_binary();
    if (!fs::exists(mofa_)) GTEST_SKIP() << "no mofa binary at " << mofa_;
    dir_ = fs::temp_directory_path() / ("mofa_data_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "data");
    const Corpus corpus = test::tiny_corpus(12, 80, 160);
    std::string error;
    for (size_t i = 0; i < corpus.clips.size(); ++i)
      ASSERT_TRUE(write_bvh_file((dir_ / "data" / ("clip_" + std::to_string(i) + ".bvh")).string(), corpus.clips[i],
                                 &error))
          << error;
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  test::CliRun mofa(const std::string& args) const { return test::run_mofa(mofa_, args); }
  std::string root() const { return " --root '" + (dir_ / "data").string() + "' --no-cache"; }

  fs::path mofa_, dir_;
};

TEST_F(DataCliTest, StatsCountTheClipsAndSplitListsFilesThatExist) {
  const test::CliRun stats = mofa("data stats --json" + root());
  ASSERT_EQ(stats.status, 0) << stats.output;
  std::string last = stats.output;  // the JSON is the last line
  while (!last.empty() && last.back() == '\n') last.pop_back();
  const nlohmann::json j = nlohmann::json::parse(last.substr(last.rfind('\n') + 1));
  EXPECT_EQ(j.at("clips").get<int>(), 12) << j.dump();

  size_t listed = 0;
  for (const char* set : {"val", "train"}) {
    const test::CliRun split = mofa(std::string("data split --set ") + set + root());
    ASSERT_EQ(split.status, 0) << split.output;
    std::istringstream lines(split.output);
    for (std::string line; std::getline(lines, line);) {
      if (line.empty()) continue;
      EXPECT_TRUE(fs::exists(line)) << line;
      ++listed;
    }
  }
  EXPECT_EQ(listed, 12u);  // every clip on exactly one side
}

TEST_F(DataCliTest, MissingCorporaAndBadFlagsAreNamed) {
  const test::CliRun missing = mofa("data stats --root /no/such/corpus --no-cache");
  EXPECT_EQ(missing.status, 1) << missing.output;
  EXPECT_NE(missing.output.find("/no/such/corpus"), std::string::npos) << missing.output;
  EXPECT_EQ(mofa("data frobnicate").status, 2);
  EXPECT_EQ(mofa("data split --set neither" + root()).status, 2);
  const test::CliRun encoder = mofa("train-encoder --steps 2 --root /no/such/corpus --no-cache --out x.mofa");
  EXPECT_EQ(encoder.status, 1) << encoder.output;
  EXPECT_NE(encoder.output.find("/no/such/corpus"), std::string::npos) << encoder.output;
  EXPECT_EQ(mofa("train-encoder --steps 2").status, 2);  // --out is required
  // A number that is not one, or not all one, or out of range, names the option and what it got.
  for (const char* bad : {"x", "3x", "", "99999999999999999999"}) {
    const test::CliRun steps = mofa(std::string("train-encoder --out x.mofa --steps '") + bad + "'");
    EXPECT_EQ(steps.status, 2) << steps.output;
    EXPECT_NE(steps.output.find(std::string("--steps expects an integer, got '") + bad + "'"), std::string::npos)
        << steps.output;
  }
  const test::CliRun lr = mofa("train-encoder --out x.mofa --lr 1e-3e");
  EXPECT_EQ(lr.status, 2) << lr.output;
  EXPECT_NE(lr.output.find("--lr expects a number, got '1e-3e'"), std::string::npos) << lr.output;
}

TEST_F(DataCliTest, TrainEncoderWritesAModelAndAFailedWriteKeepsThePreviousOne) {
  const std::string out = (dir_ / "encoder.mofa").string();
  const std::string args = "train-encoder --steps 3 --batch 8" + root() + " --out '" + out + "'";
  const test::CliRun first = mofa(args);
  ASSERT_EQ(first.status, 0) << first.output;
  ModelFile m;
  std::string error;
  ASSERT_TRUE(read_model_file(out, &m, &error)) << error;
  EXPECT_FALSE(m.tensors.empty());
  const std::string before = test::file_bytes(out);
  ASSERT_GT(before.size(), 8192u);

  // The child inherits the limit: its model write fails, the run says so.
  const test::CliRun limited = test::with_file_size_limit(8192, [&] { return mofa(args); });
  EXPECT_EQ(limited.status, 1) << limited.output;
  EXPECT_NE(limited.output.find(out), std::string::npos) << limited.output;
  EXPECT_TRUE(test::file_bytes(out) == before);
  test::expect_no_leftovers(out);
}

}  // namespace
}  // namespace mofa

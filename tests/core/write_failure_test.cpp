// Every core writer under a write that fails as on a full disk: false, an
// error naming the file, the previous file byte for byte, no temporary left.
// (The model file: model_file_test; the checkpoint: tests/torch; project,
// autosave and preferences: tests/editor. docs/reliability.md lists them.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "bvh/bvh.h"
#include "clip_fixtures.h"
#include "disk_full.h"
#include "export/clip_export.h"
#include "io/file_io.h"
#include "io/png.h"
#include "train/loss_log.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class WriteFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mofa_write_failure_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    clip_ = test::random_clip(test::bandai_like_skeleton(), 200, 3);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `write(path)` once unlimited (the previous file), then under a 2 KB
  // limit, which every case here writes past.
  template <class W>
  void expect_failure_keeps_old(const std::string& name, W write) {
    const fs::path p = dir_ / name;
    std::string error;
    ASSERT_TRUE(write(p.string(), &error)) << error;
    const std::string before = test::file_bytes(p);
    ASSERT_GT(before.size(), 2048u) << name << ": the case must write past the limit";
    const bool ok = test::with_file_size_limit(2048, [&] { return write(p.string(), &error); });
    EXPECT_FALSE(ok) << name;
    EXPECT_NE(error.find(p.string()), std::string::npos) << error;
    EXPECT_TRUE(test::file_bytes(p) == before) << name << " changed";
    test::expect_no_leftovers(p);
  }

  fs::path dir_;
  Clip clip_;
};

TEST_F(WriteFailure, AtomicFileWrite) {
  expect_failure_keeps_old("f.txt", [](const std::string& p, std::string* e) {
    return write_file_atomic(p, std::string(10000, 'x'), e);
  });
}

TEST_F(WriteFailure, Png) {
  expect_failure_keeps_old("shot.png", [](const std::string& p, std::string* e) {
    std::mt19937 rng(1);
    std::vector<uint8_t> rgb(128 * 128 * 3);
    for (uint8_t& v : rgb) v = static_cast<uint8_t>(rng());  // noise: does not compress under the limit
    return write_png_rgb(p, 128, 128, rgb, e);
  });
}

TEST_F(WriteFailure, BvhFile) {
  expect_failure_keeps_old("clip.bvh", [&](const std::string& p, std::string* e) { return write_bvh_file(p, clip_, e); });
}

TEST_F(WriteFailure, ExportGlbGltfAndBvh) {
  for (const char* name : {"clip.glb", "clip.gltf", "export.bvh"})
    expect_failure_keeps_old(name, [&](const std::string& p, std::string* e) { return export_clip(clip_, p, e); });
}

TEST_F(WriteFailure, LossLogAppendAndRewrite) {
  const fs::path p = dir_ / "losses.csv";
  LossLog log;
  std::string error;
  ASSERT_TRUE(log.open(p.string(), -1, &error)) << error;
  LossRow row;
  for (int i = 0; i < 100; ++i) {
    row.step = i;
    ASSERT_TRUE(log.append(row, &error)) << error;
  }
  const std::string before = test::file_bytes(p);
  ASSERT_GT(before.size(), 2048u);
  // An append past the limit is cut back off: the rows before it stay whole.
  row.step = 100;
  EXPECT_FALSE(test::with_file_size_limit(before.size() + 4, [&] { return log.append(row, &error); }));
  EXPECT_NE(error.find(p.string()), std::string::npos) << error;
  EXPECT_TRUE(test::file_bytes(p) == before);
  // A resumed run rewrites the log (through a temporary file).
  LossLog resumed;
  EXPECT_FALSE(test::with_file_size_limit(2048, [&] { return resumed.open(p.string(), 99, &error); }));
  EXPECT_TRUE(test::file_bytes(p) == before);
  test::expect_no_leftovers(p);
}

}  // namespace
}  // namespace mofa

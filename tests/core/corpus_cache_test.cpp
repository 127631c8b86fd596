// The corpus loader and its cache on a small corpus written into a temp dir.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bvh/bvh.h"
#include "data/corpus.h"
#include "data/corpus_cache.h"

namespace fs = std::filesystem;
using namespace mofa;

namespace {

Clip two_joint_clip(int frames, float wiggle) {
  Clip c;
  c.skeleton.names = {"Hips", "Spine"};
  c.skeleton.parents = {-1, 0};
  c.skeleton.offsets = {Vec3(0), Vec3(0, 10, 0)};
  c.skeleton.end_sites = {Vec3(0), Vec3(0, 5, 0)};
  c.skeleton.has_end_site = {0, 1};
  c.fps = 30;
  c.num_frames = frames;
  for (int f = 0; f < frames; ++f) {
    c.rotations.push_back(quat_from_yaw(0.01f * f));
    c.rotations.push_back(quat_from_axis_angle(Vec3(1, 0, 0), wiggle * f));
    c.root_positions.push_back(Vec3(f, 90, 0));
  }
  return c;
}

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

class CorpusCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mofa_corpus_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    root_ = dir_ / "root";
    write_text(root_ / "set/cfg/content_label.txt", "walk\nrun\n");
    write_text(root_ / "set/cfg/style_label.txt", "happy\nsad\n");
    for (int i = 0; i < 3; ++i) {
      const std::string name = "set/data/clip" + std::to_string(i);
      write_text(root_ / (name + ".bvh"), bvh_text(two_joint_clip(10 + i, 0.02f)));
      write_text(root_ / (name + ".json"), "{\"content\": " + std::to_string(i % 2) + ", \"style\": 1}");
    }
    options_.root = root_.string();
    options_.cache_path = (dir_ / "cache.bin").string();
    options_.threads = 2;
  }
  void TearDown() override { fs::remove_all(dir_); }

  CorpusLoadReport load(Corpus* corpus) {
    CorpusLoadReport report;
    std::string error;
    EXPECT_TRUE(load_corpus(options_, corpus, &error, &report)) << error;
    return report;
  }

  fs::path dir_, root_;
  CorpusOptions options_;
};

TEST_F(CorpusCacheTest, LoadsLabelsAndUsesTheCacheTheSecondTime) {
  Corpus a, b;
  EXPECT_FALSE(load(&a).from_cache);
  ASSERT_EQ(a.clips.size(), 3u);
  EXPECT_EQ(a.infos[0].path, "set/data/clip0.bvh");
  EXPECT_EQ(a.infos[0].dataset, "set");
  EXPECT_EQ(a.infos[0].content, "walk");
  EXPECT_EQ(a.infos[1].content, "run");
  EXPECT_EQ(a.infos[2].style, "sad");
  EXPECT_EQ(a.clips[2].num_frames, 12);

  const CorpusLoadReport warm = load(&b);
  EXPECT_TRUE(warm.from_cache) << warm.cache_status;
  ASSERT_EQ(b.clips.size(), a.clips.size());
  for (size_t i = 0; i < a.clips.size(); ++i) {
    EXPECT_EQ(b.infos[i].content, a.infos[i].content);
    EXPECT_EQ(b.clips[i].num_frames, a.clips[i].num_frames);
    EXPECT_EQ(b.clips[i].skeleton.names, a.clips[i].skeleton.names);
    for (size_t k = 0; k < a.clips[i].rotations.size(); ++k)
      EXPECT_TRUE(same_rotation(a.clips[i].rotations[k], b.clips[i].rotations[k]));
  }
}

TEST_F(CorpusCacheTest, ChangedContentRebuildsTouchedContentDoesNot) {
  Corpus c;
  load(&c);
  // Same bytes, new mtime: content hash says current.
  const fs::path clip0 = root_ / "set/data/clip0.bvh";
  fs::last_write_time(clip0, fs::last_write_time(clip0) + std::chrono::seconds(5));
  EXPECT_TRUE(load(&c).from_cache);
  // Different motion, same size on disk is not needed: any content change rebuilds.
  write_text(clip0, bvh_text(two_joint_clip(10, 0.03f)));
  fs::last_write_time(clip0, fs::last_write_time(clip0) + std::chrono::seconds(10));
  const CorpusLoadReport r = load(&c);
  EXPECT_FALSE(r.from_cache);
  EXPECT_NE(r.cache_status.find("clip0.bvh"), std::string::npos) << r.cache_status;
}

TEST_F(CorpusCacheTest, LabelEditsAndNewFilesRebuild) {
  Corpus c;
  load(&c);
  write_text(root_ / "set/cfg/content_label.txt", "stroll\nsprint\n");
  EXPECT_FALSE(load(&c).from_cache);
  EXPECT_EQ(c.infos[0].content, "stroll");
  write_text(root_ / "set/data/clip9.bvh", bvh_text(two_joint_clip(5, 0.02f)));
  EXPECT_FALSE(load(&c).from_cache);
  EXPECT_EQ(c.clips.size(), 4u);
  EXPECT_EQ(c.infos[3].content, "");  // no .json: no label
}

TEST_F(CorpusCacheTest, CorruptOrTruncatedCacheIsRebuiltNotTrusted) {
  Corpus c;
  load(&c);
  const auto size = fs::file_size(options_.cache_path);
  fs::resize_file(options_.cache_path, size / 2);
  CorpusLoadReport r = load(&c);
  EXPECT_FALSE(r.from_cache);
  EXPECT_NE(r.cache_status.find("truncated or corrupt"), std::string::npos) << r.cache_status;
  EXPECT_EQ(c.clips.size(), 3u);
  {  // flip one byte in the payload
    std::fstream f(options_.cache_path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x7f');
  }
  r = load(&c);
  EXPECT_FALSE(r.from_cache);
  EXPECT_TRUE(load(&c).from_cache);
  write_text(options_.cache_path, "not a cache");
  r = load(&c);
  EXPECT_NE(r.cache_status.find("not a corpus cache"), std::string::npos) << r.cache_status;
}

TEST_F(CorpusCacheTest, BrokenFilesAreSkippedWithTheirName) {
  write_text(root_ / "set/data/broken.bvh", "HIERARCHY\nROOT Hips\n{\n");
  Corpus c;
  load(&c);
  EXPECT_EQ(c.clips.size(), 3u);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("broken.bvh:"), std::string::npos) << c.warnings[0];
  EXPECT_TRUE(load(&c).from_cache);
  EXPECT_EQ(c.warnings.size(), 1u);  // the warning survives the cache
}

TEST(Corpus, MissingOrEmptyRootIsAClearError) {
  Corpus c;
  std::string error;
  CorpusOptions o;
  o.root = "/nonexistent/mofa-root";
  EXPECT_FALSE(load_corpus(o, &c, &error));
  EXPECT_NE(error.find("/nonexistent/mofa-root"), std::string::npos) << error;
  const fs::path empty = fs::temp_directory_path() / "mofa_empty_root";
  fs::create_directories(empty);
  o.root = empty.string();
  EXPECT_FALSE(load_corpus(o, &c, &error));
  EXPECT_NE(error.find("no readable BVH"), std::string::npos) << error;
  fs::remove_all(empty);
}

}  // namespace

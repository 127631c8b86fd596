// The shared corpus as the set-up scripts unpack it. Skips, visibly, when the
// corpus is not there (a machine without ../shared).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "data/corpus.h"
#include "data/split.h"

namespace fs = std::filesystem;
using namespace mofa;

namespace {

const Corpus* shared_corpus() {
  static Corpus corpus;
  static bool tried = false, ok = false;
  if (!tried) {
    tried = true;
    CorpusOptions o;
    o.root = default_corpus_root();
    if (!fs::is_directory(o.root)) return nullptr;
    o.cache_path = (fs::temp_directory_path() / "mofa_test_corpus_cache.bin").string();
    std::string error;
    ok = load_corpus(o, &corpus, &error);
    EXPECT_TRUE(ok) << error;
  }
  return ok ? &corpus : nullptr;
}

#define REQUIRE_CORPUS(c)                                                                       \
  const Corpus* c = shared_corpus();                                                            \
  if (!c) GTEST_SKIP() << "corpus not found at " << default_corpus_root()                      \
                       << " (run scripts/setup.sh or set MOFA_DATA_ROOT); skipping corpus test"

TEST(SharedCorpus, CountsMatchTheArchiveReadme) {
  REQUIRE_CORPUS(c);
  long frames = 0;
  double seconds = 0;
  for (const Clip& clip : c->clips) {
    frames += clip.num_frames;
    seconds += clip.num_frames / clip.fps;
    EXPECT_NEAR(clip.fps, 30.0f, 1e-3f);
  }
  EXPECT_TRUE(c->warnings.empty()) << c->warnings.front();
  EXPECT_EQ(c->clips.size(), 2971u);
  EXPECT_EQ(frames, 402401);
  EXPECT_NEAR(seconds / 3600.0, 3.73, 0.005);
}

TEST(SharedCorpus, EveryClipHasLabelsAndTheCollapsedSkeleton) {
  REQUIRE_CORPUS(c);
  std::set<std::string> contents, styles;
  for (size_t i = 0; i < c->clips.size(); ++i) {
    const ClipInfo& info = c->infos[i];
    EXPECT_FALSE(info.content.empty()) << info.path;
    EXPECT_FALSE(info.style.empty()) << info.path;
    contents.insert(info.content);
    styles.insert(info.style);
    const Skeleton& s = c->clips[i].skeleton;
    ASSERT_EQ(s.num_joints(), 21) << info.path;
    EXPECT_EQ(s.names[0], "Hips") << info.path;  // joint_Root collapsed
  }
  // dataset-1: 17 contents x 15 styles, less dance-long (its one BVH is
  // missing upstream, its .json is not); dataset-2: 10 x 7.
  EXPECT_EQ(contents.size(), 26u);
  EXPECT_EQ(styles.size(), 22u);
}

TEST(SharedCorpus, SplitHoldsOutAboutTenPercentOfClips) {
  REQUIRE_CORPUS(c);
  size_t val = 0;
  for (const ClipInfo& info : c->infos) val += split_of(info.path) == Split::kVal;
  EXPECT_GT(val, c->infos.size() * 7 / 100);
  EXPECT_LT(val, c->infos.size() * 13 / 100);
}

}  // namespace

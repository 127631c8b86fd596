#include <gtest/gtest.h>

#include "data/quality.h"
#include "data/split.h"

using namespace mofa;

TEST(Quality, LastMatchingRuleWins) {
  QualityManifest m;
  std::string error;
  ASSERT_TRUE(parse_quality_manifest(
      R"({"version": 1, "default": "high", "rules": [
           {"match": "set-1/*", "quality": "low"},
           {"match": "set-1/data/keep_*", "quality": "high"}]})",
      "m.json", &m, &error))
      << error;
  EXPECT_EQ(m.quality_of("set-2/data/a.bvh"), Quality::kHigh);
  EXPECT_EQ(m.quality_of("set-1/data/a.bvh"), Quality::kLow);
  EXPECT_EQ(m.quality_of("set-1/data/keep_a.bvh"), Quality::kHigh);
}

TEST(Quality, BadManifestsNameTheFileAndTheProblem) {
  QualityManifest m;
  std::string error;
  const char* bad[] = {"", "[]", R"({"version": 2})", R"({"version": 1, "default": "medium"})",
                       R"({"version": 1, "rules": {}})", R"({"version": 1, "rules": [{"match": "*"}]})",
                       R"({"version": 1, "rules": [{"match": 3, "quality": "low"}]})"};
  for (const char* text : bad) {
    EXPECT_FALSE(parse_quality_manifest(text, "q.json", &m, &error)) << text;
    EXPECT_EQ(error.rfind("q.json:", 0), 0u) << error;
  }
  EXPECT_FALSE(load_quality_manifest("/nonexistent/q.json", &m, &error));
  EXPECT_NE(error.find("/nonexistent/q.json"), std::string::npos);
}

TEST(Split, DeterministicRoughlyTheFractionAndSeeded) {
  int val = 0, moved = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const std::string p = "set/data/clip_" + std::to_string(i) + ".bvh";
    const Split s = split_of(p);
    EXPECT_EQ(s, split_of(p));
    val += s == Split::kVal;
    moved += s != split_of(p, kDefaultValFraction, 7);
  }
  EXPECT_NEAR(val / double(n), kDefaultValFraction, 0.02);
  EXPECT_GT(moved, 0);  // another seed gives another split
  EXPECT_EQ(split_of("x", 0.0), Split::kTrain);
  EXPECT_EQ(split_of("x", 1.0), Split::kVal);
}

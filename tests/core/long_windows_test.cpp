#include "model/long_windows.h"

#include <gtest/gtest.h>

namespace mofa {
namespace {

TEST(LongWindows, StartsCoverTheClipAndTheLastEndsAtItsEnd) {
  EXPECT_EQ(window_starts(120, 120, 80), std::vector<int>({0}));
  EXPECT_EQ(window_starts(40, 120, 80), std::vector<int>({0}));
  EXPECT_EQ(window_starts(200, 120, 80), std::vector<int>({0, 80}));
  EXPECT_EQ(window_starts(121, 120, 80), std::vector<int>({0, 1}));
  EXPECT_EQ(window_starts(600, 120, 80), std::vector<int>({0, 80, 160, 240, 320, 400, 480}));
  for (int frames = 121; frames <= 2400; frames += 37) {
    const std::vector<int> s = window_starts(frames, 120, window_stride(120));
    ASSERT_EQ(s.front(), 0);
    ASSERT_EQ(s.back() + 120, frames) << frames;
    for (size_t i = 1; i < s.size(); ++i) {
      ASSERT_GT(s[i], s[i - 1]);
      ASSERT_LE(s[i] - s[i - 1], 80) << frames;  // every seam has at least 40 frames of overlap
    }
  }
}

TEST(LongWindows, SeamsAreWhereWindowsBeginAndEndInsideTheClip) {
  EXPECT_TRUE(window_seams(120, 120, 80).empty());
  EXPECT_EQ(window_seams(200, 120, 80), std::vector<int>({80, 119}));
  EXPECT_EQ(window_seams(360, 120, 80), std::vector<int>({80, 119, 160, 199, 240, 279}));
}

TEST(LongWindows, WeightsFallTowardTheEdgesAndStayPositive) {
  EXPECT_EQ(window_stride(120), 80);
  EXPECT_EQ(window_stride(1), 1);
  for (int window : {48, 120, 121}) {
    for (int i = 0; i < window; ++i) {
      EXPECT_GT(window_weight(i, window), 0.0f);
      EXPECT_FLOAT_EQ(window_weight(i, window), window_weight(window - 1 - i, window));
      if (i > 0 && i < window / 2) {
        EXPECT_GT(window_weight(i, window), window_weight(i - 1, window));
      }
    }
  }
}

}  // namespace
}  // namespace mofa

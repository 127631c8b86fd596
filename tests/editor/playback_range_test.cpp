// The timeline's start and end fields: typing an end before the start used
// to collapse the range to one frame (start 500, end 100 became 100..100).
#include <gtest/gtest.h>

#include "ui_timeline.h"

namespace mofa {
namespace {

TEST(PlaybackRange, AnEndBeforeTheStartSwaps) {
  TimelineState t;
  EXPECT_FALSE(set_playback_range(&t, 500, 599, 599));
  EXPECT_EQ(t.play_first, 500);
  EXPECT_EQ(t.play_last, -1);  // at the last frame: follows the clip's length
  EXPECT_TRUE(set_playback_range(&t, 500, 100, 599));
  EXPECT_EQ(t.play_first, 100);
  EXPECT_EQ(t.play_last, 500);
  EXPECT_FALSE(set_playback_range(&t, 20, 30, 599));
  EXPECT_EQ(t.play_first, 20);
  EXPECT_EQ(t.play_last, 30);
  EXPECT_FALSE(set_playback_range(&t, -5, 9000, 599));  // clamped into the clip
  EXPECT_EQ(t.play_first, 0);
  EXPECT_EQ(t.play_last, -1);
}

}  // namespace
}  // namespace mofa

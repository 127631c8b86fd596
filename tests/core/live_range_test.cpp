// A drag's preview redoes at most kLiveRangeFrames, the middle of what the
// edit changed; a shorter change is left as it is.
#include "model/live.h"

#include <gtest/gtest.h>

namespace mofa {
namespace {

TEST(LiveRange, ALongChangeIsCutToItsMiddle) {
  int first = 180, last = 420;  // a moved path point's two spline segments either side
  clamp_live_range(&first, &last);
  EXPECT_EQ(last - first + 1, kLiveRangeFrames);
  EXPECT_EQ(first + last, 180 + 420 - 1);  // centred on the change (to a frame)
  first = 10, last = 10 + kLiveRangeFrames - 1;
  clamp_live_range(&first, &last);
  EXPECT_EQ(first, 10);
  EXPECT_EQ(last, 10 + kLiveRangeFrames - 1);
}

}  // namespace
}  // namespace mofa

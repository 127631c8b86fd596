// name=value option lists: the splitter and the two options built on it.
#include "io/assignments.h"

#include <gtest/gtest.h>

#include "train/train_config.h"

namespace mofa {
namespace {

TEST(AssignmentsTest, SplitsAtCommasAndRefusesItemsWithoutAValue) {
  std::vector<std::pair<std::string, std::string>> items;
  std::string error;
  ASSERT_TRUE(split_assignments("rot=1,foot=0.01", "loss weights", &items, &error)) << error;
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0], (std::pair<std::string, std::string>{"rot", "1"}));
  EXPECT_EQ(items[1], (std::pair<std::string, std::string>{"foot", "0.01"}));
  for (const char* bad : {"", "rot", "rot=", "rot=1,", ",rot=1", "rot=1,,foot=2"}) {
    EXPECT_FALSE(split_assignments(bad, "loss weights", &items, &error)) << bad;
    EXPECT_EQ(error.rfind("loss weights: expected name=value", 0), 0u) << bad << ": " << error;
  }
}

TEST(AssignmentsTest, LossWeightsSetOnlyTheTermsGiven) {
  LossWeights w;
  const LossWeights defaults;
  std::string error;
  ASSERT_TRUE(parse_loss_weights("contact=0.1,foot=0.01", &w, &error)) << error;
  EXPECT_FLOAT_EQ(w.contact, 0.1f);
  EXPECT_FLOAT_EQ(w.foot, 0.01f);
  EXPECT_FLOAT_EQ(w.rot, defaults.rot);
  for (const char* bad : {"rot=-1", "rot=nan", "rot=1x", "rots=1", "rot"}) {
    EXPECT_FALSE(parse_loss_weights(bad, &w, &error)) << bad;
    EXPECT_NE(error.find("loss weights"), std::string::npos) << bad << ": " << error;
  }
}

}  // namespace
}  // namespace mofa

// Skeleton <-> JSON: exact round trip, and a clear error naming the field for
// each kind of bad input.
#include "skeleton/skeleton_json.h"

#include <gtest/gtest.h>

#include <functional>

#include "clip_fixtures.h"

namespace mofa {
namespace {

void expect_same(const Skeleton& a, const Skeleton& b) {
  ASSERT_EQ(a.num_joints(), b.num_joints());
  EXPECT_EQ(a.names, b.names);
  EXPECT_EQ(a.parents, b.parents);
  EXPECT_EQ(a.has_end_site, b.has_end_site);
  for (int j = 0; j < a.num_joints(); ++j) {
    EXPECT_EQ(a.offsets[j], b.offsets[j]) << j;  // bit for bit
    if (a.has_end_site[j]) {
      EXPECT_EQ(a.end_sites[j], b.end_sites[j]) << j;
    }
  }
}

TEST(SkeletonJson, RoundTripIsExact) {
  for (const Skeleton& s : {test::world_aligned_skeleton(), test::bandai_like_skeleton()}) {
    const nlohmann::json j = skeleton_to_json(s);
    Skeleton back;
    std::string error;
    ASSERT_TRUE(skeleton_from_json(j, &back, &error)) << error;
    expect_same(s, back);
    // Through text too, as a model file stores it.
    Skeleton text;
    ASSERT_TRUE(skeleton_from_json(nlohmann::json::parse(j.dump()), &text, &error)) << error;
    expect_same(s, text);
  }
}

TEST(SkeletonJson, EndSitesOnlyWhereTheJointHasOne) {
  const nlohmann::json j = skeleton_to_json(test::world_aligned_skeleton());
  EXPECT_FALSE(j["joints"][0].contains("end_site"));  // Hips
  EXPECT_TRUE(j["joints"][4].contains("end_site"));   // LeftToeBase
  EXPECT_EQ(j["joints"][4]["name"], "LeftToeBase");
}

// Each bad document and a piece of the error it must give.
TEST(SkeletonJson, ErrorsNameTheField) {
  const nlohmann::json good = skeleton_to_json(test::world_aligned_skeleton());
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    const char* expect;
  };
  const Case cases[] = {
      {[](nlohmann::json& j) { j = nlohmann::json::array(); }, "skeleton: expected a JSON object"},
      {[](nlohmann::json& j) { j.erase("joints"); }, "skeleton.joints: missing"},
      {[](nlohmann::json& j) { j["joints"] = nlohmann::json::array(); },
       "skeleton.joints: expected a non-empty array"},
      {[](nlohmann::json& j) { j["bones"] = 1; }, "skeleton.bones: unknown field"},
      {[](nlohmann::json& j) { j["joints"][2]["name"] = ""; }, "skeleton.joints[2].name"},
      {[](nlohmann::json& j) { j["joints"][2].erase("parent"); },
       "skeleton.joints[2].parent: expected an integer"},
      {[](nlohmann::json& j) { j["joints"][0]["parent"] = 0; },
       "skeleton.joints[0].parent: 0 (the first joint is the root"},
      {[](nlohmann::json& j) { j["joints"][3]["parent"] = 3; },
       "skeleton.joints[3].parent: 3 is not an earlier joint"},
      {[](nlohmann::json& j) { j["joints"][3]["parent"] = -1; },
       "skeleton.joints[3].parent: -1 is not an earlier joint"},
      {[](nlohmann::json& j) {
         j["joints"][3]["offset"] = {1, 2};
       },
       "skeleton.joints[3].offset: expected 3 numbers"},
      {[](nlohmann::json& j) { j["joints"][3].erase("offset"); }, "skeleton.joints[3].offset: missing"},
      {[](nlohmann::json& j) {
         j["joints"][4]["end_site"] = {1, "x", 2};
       },
       "skeleton.joints[4].end_site: expected 3 numbers"},
      {[](nlohmann::json& j) { j["joints"][4]["tip"] = 1; }, "skeleton.joints[4].tip: unknown field"},
      // Spine's parent LeftLeg is earlier but not on the depth-first path
      // from the joint before it: Skeleton::valid's message.
      {[](nlohmann::json& j) { j["joints"][9]["parent"] = 2; }, "depth-first"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    c.edit(j);
    Skeleton s = test::bandai_like_skeleton();
    const Skeleton before = s;
    std::string error;
    EXPECT_FALSE(skeleton_from_json(j, &s, &error)) << c.expect;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "got: " << error << "\nwanted: " << c.expect;
    expect_same(s, before);  // untouched
  }
}

}  // namespace
}  // namespace mofa

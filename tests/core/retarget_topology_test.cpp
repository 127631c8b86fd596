// Rigs whose joint names follow no known scheme map by their shape
// (core/retarget/topology): Khronos' RiggedFigure (torso_joint_1,
// leg_joint_L_1, ...) plays our capture walk and gives it back within 5
// degrees a limb; our own rig renamed to nonsense maps onto itself; a rig
// without legs is refused, naming what is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "capture_walk.h"
#include "character/import_character.h"
#include "clip_fixtures.h"
#include "retarget/joint_map.h"
#include "retarget/retarget.h"

namespace mofa {
namespace {

const std::string kFigure = std::string(MOFA_TEST_DATA) + "/characters/RiggedFigure.glb";

Character rigged_figure() {
  Character c;
  std::vector<std::string> warnings;
  std::string error;
  EXPECT_TRUE(load_character(kFigure, &c, &warnings, &error)) << error;
  return c;
}

// Per frame and limb bone of ours (upper arm, forearm, thigh, shin, foot):
// the angle in degrees between the bone in `a` and in `b`.
std::vector<float> limb_angles(const Clip& a, const Clip& b) {
  const std::vector<std::pair<std::string, std::string>> limbs = {
      {"UpperArm_L", "LowerArm_L"}, {"LowerArm_L", "Hand_L"}, {"UpperArm_R", "LowerArm_R"},
      {"LowerArm_R", "Hand_R"},     {"UpperLeg_L", "LowerLeg_L"}, {"LowerLeg_L", "Foot_L"},
      {"Foot_L", "Toes_L"},         {"UpperLeg_R", "LowerLeg_R"}, {"LowerLeg_R", "Foot_R"},
      {"Foot_R", "Toes_R"},         {"Spine", "Chest"},           {"Chest", "Neck"}};
  const std::vector<Vec3> pa = clip_joint_positions(a), pb = clip_joint_positions(b);
  const int J = a.num_joints();
  std::vector<float> out;
  for (int f = 0; f < a.num_frames; ++f)
    for (const auto& [from, to] : limbs) {
      const int i = a.skeleton.find(from), k = a.skeleton.find(to);
      const Vec3 da = glm::normalize(pa[f * J + k] - pa[f * J + i]), db = glm::normalize(pb[f * J + k] - pb[f * J + i]);
      out.push_back(glm::degrees(std::acos(std::clamp(glm::dot(da, db), -1.0f, 1.0f))));
    }
  return out;
}

float percentile(std::vector<float> v, float q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

// Our capture walk's rig with every joint renamed to nonsense.
Clip renamed(Clip c) {
  for (int j = 0; j < c.num_joints(); ++j) c.skeleton.names[j] = "bone" + std::to_string(j * 7 % 23) + "x";
  return c;
}

TEST(Topology, RiggedFigureMapsByItsShape) {
  const Character fig = rigged_figure();
  ASSERT_EQ(fig.skeleton.num_joints(), 19);
  std::vector<std::string> notes;
  bool sides = false;
  const std::vector<BodyPart> parts = body_parts(fig.skeleton, &notes, nullptr, &sides);
  EXPECT_TRUE(sides);
  const std::vector<std::pair<std::string, BodyPart>> want = {
      {"torso_joint_1", BodyPart::kHips},      {"torso_joint_2", BodyPart::kSpine},
      {"torso_joint_3", BodyPart::kChest},     {"neck_joint_1", BodyPart::kNeck},
      {"neck_joint_2", BodyPart::kHead},       {"arm_joint_L_1", BodyPart::kUpperArmL},
      {"arm_joint_L_2", BodyPart::kLowerArmL}, {"arm_joint_L_3", BodyPart::kHandL},
      {"arm_joint_R_1", BodyPart::kUpperArmR}, {"arm_joint_R_2", BodyPart::kLowerArmR},
      {"arm_joint_R_3", BodyPart::kHandR},     {"leg_joint_L_1", BodyPart::kUpperLegL},
      {"leg_joint_L_2", BodyPart::kLowerLegL}, {"leg_joint_L_3", BodyPart::kFootL},
      {"leg_joint_L_5", BodyPart::kToesL},     {"leg_joint_R_1", BodyPart::kUpperLegR},
      {"leg_joint_R_2", BodyPart::kLowerLegR}, {"leg_joint_R_3", BodyPart::kFootR},
      {"leg_joint_R_5", BodyPart::kToesR}};
  for (const auto& [name, part] : want) {
    const int j = fig.skeleton.find(name);
    ASSERT_GE(j, 0) << name;
    EXPECT_EQ(parts[j], part) << name << " is " << body_part_name(parts[j]);
  }
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("hips 'torso_joint_1'"), std::string::npos) << notes[0];
  // Its file is Z up under a Z_UP node: it stands up in centimetres.
  EXPECT_NEAR(fig.bind_positions[fig.skeleton.find("torso_joint_1")].y, 68.6f, 1.0f);
  EXPECT_GT(leg_length(fig.skeleton), 50.0f);
}

// All 19 joints driven; every limb bone on the figure points where ours
// does (one way: a round trip alone would hide left and right swapped), and
// back onto our rig within 5 degrees (p95) a limb.
TEST(Topology, CaptureWalkOntoRiggedFigureAndBack) {
  const Clip ours = test::capture_walk();
  const Character fig = rigged_figure();
  Clip on_fig, back;
  int driven = 0;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(retarget_by_names(ours, fig.skeleton, &on_fig, &driven, &warnings, &error)) << error;
  EXPECT_EQ(driven, 19);
  const std::vector<Vec3> po = clip_joint_positions(ours), pf = clip_joint_positions(on_fig);
  const std::vector<std::pair<std::string, std::string>> bones = {
      {"UpperLeg_L", "LowerLeg_L"},      {"leg_joint_L_1", "leg_joint_L_2"}, {"LowerLeg_R", "Foot_R"},
      {"leg_joint_R_2", "leg_joint_R_3"}, {"UpperArm_L", "LowerArm_L"},      {"arm_joint_L_1", "arm_joint_L_2"},
      {"LowerArm_R", "Hand_R"},          {"arm_joint_R_2", "arm_joint_R_3"}};
  const int jo = ours.num_joints(), jf = on_fig.num_joints();
  float worst = 0.0f;
  for (int f = 0; f < ours.num_frames; f += 5)
    for (size_t b = 0; b < bones.size(); b += 2) {
      const int oa = ours.skeleton.find(bones[b].first), ob = ours.skeleton.find(bones[b].second);
      const int fa = fig.skeleton.find(bones[b + 1].first), fb = fig.skeleton.find(bones[b + 1].second);
      const Vec3 d_o = glm::normalize(po[f * jo + ob] - po[f * jo + oa]);
      const Vec3 d_f = glm::normalize(pf[f * jf + fb] - pf[f * jf + fa]);
      worst = std::max(worst, glm::degrees(std::acos(std::clamp(glm::dot(d_o, d_f), -1.0f, 1.0f))));
    }
  EXPECT_LT(worst, 1.0f);

  int driven_back = 0;
  ASSERT_TRUE(retarget_by_names(on_fig, ours.skeleton, &back, &driven_back, &warnings, &error)) << error;
  EXPECT_EQ(driven_back, 19);  // all but the shoulders, which the figure has not
  const std::vector<float> angles = limb_angles(ours, back);
  EXPECT_LT(percentile(angles, 0.95f), 5.0f);
}

// Our rig with nonsense names maps onto ours joint for joint by its shape
// alone. Its rest pose holds the legs and arms out every which way, so its
// sides come from its first frame; without a frame it is refused.
TEST(Topology, RenamedRigMapsOntoOursByItsShape) {
  const Clip ours = test::capture_walk(), odd = renamed(ours);
  const std::vector<Vec3> pose = first_frame_positions(odd);
  JointMap map;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(auto_joint_map(odd.skeleton, ours.skeleton, &map, &warnings, &error, &pose)) << error;
  for (int j = 0; j < ours.num_joints(); ++j) EXPECT_EQ(map.source_of[j], j) << ours.skeleton.names[j];
  // The other way, onto the renamed rig, with its frame to tell its sides.
  ASSERT_TRUE(auto_joint_map(ours.skeleton, odd.skeleton, &map, &warnings, &error, nullptr, &pose)) << error;
  for (int j = 0; j < ours.num_joints(); ++j) EXPECT_EQ(map.source_of[j], j) << ours.skeleton.names[j];
  // A clip on the renamed rig retargets by its first frame.
  Clip back;
  int driven = 0;
  ASSERT_TRUE(retarget_by_names(odd, ours.skeleton, &back, &driven, &warnings, &error)) << error;
  EXPECT_EQ(driven, ours.num_joints());
  EXPECT_LT(percentile(limb_angles(ours, back), 1.0f), 0.1f);  // float rounding
  // No pose that stands: refused, saying so.
  EXPECT_FALSE(auto_joint_map(odd.skeleton, ours.skeleton, &map, &warnings, &error));
  EXPECT_NE(error.find("left from its right"), std::string::npos) << error;
}

// A target whose shape shows no hips with two legs is refused, naming
// what it lacks, rather than left frozen.
TEST(Topology, ATargetWithoutLegsIsRefused) {
  const Clip ours = test::capture_walk();
  Skeleton snake;
  test::add_joint(&snake, "seg0", "", Vec3(0, 10, 0));
  for (int k = 1; k < 8; ++k)
    test::add_joint(&snake, "seg" + std::to_string(k), "seg" + std::to_string(k - 1), Vec3(0, 0, 20));
  JointMap map;
  std::vector<std::string> warnings;
  std::string error;
  EXPECT_FALSE(auto_joint_map(ours.skeleton, snake, &map, &warnings, &error));
  for (const char* part : {"hips", "upper_leg.L", "foot.R", "spine"})
    EXPECT_NE(error.find(part), std::string::npos) << error;
  EXPECT_NE(error.find("target"), std::string::npos) << error;
}

}  // namespace
}  // namespace mofa

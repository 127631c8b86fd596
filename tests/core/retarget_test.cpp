// Retargeting (core/retarget): joint names of several tools map to body
// parts; a CMU-style rig (31 joints, A-pose arms, other bone lengths) plays a
// capture clip of ours with every mapped bone along the source's bone in
// world space; ours -> CMU -> ours comes back within 2 degrees a joint; the
// root's path scales with hip height; maps read and write as JSON.
#include "retarget/retarget.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "bvh/bvh.h"
#include "capture_walk.h"
#include "clip_fixtures.h"
#include "retarget/joint_map.h"

namespace mofa {
namespace {

using test::add_joint;

// CMU's 31-joint hierarchy and names (as the BVH conversions of the CMU
// mocap database have them), with its own bone lengths and the arms hanging
// 45 degrees down (an A-pose) where our rig's rest pose holds them out.
Skeleton cmu_skeleton(float leg_scale = 1.0f) {
  Skeleton s;
  const float a = 0.7071f;
  add_joint(&s, "Hips", "", Vec3(0, 100 * leg_scale, 0));
  for (const char* side : {"L", "R"}) {
    const bool left = side[0] == 'L';
    const std::string pre = left ? "Left" : "Right";
    const float x = left ? 1.0f : -1.0f;
    add_joint(&s, std::string(side) + "HipJoint", "Hips", Vec3(0, 0, 0));
    add_joint(&s, pre + "UpLeg", std::string(side) + "HipJoint", Vec3(x * 10, -6, 2));
    add_joint(&s, pre + "Leg", pre + "UpLeg", Vec3(x * 2, -45 * leg_scale, 0));
    add_joint(&s, pre + "Foot", pre + "Leg", Vec3(0, -43 * leg_scale, -3));
    add_joint(&s, pre + "ToeBase", pre + "Foot", Vec3(0, -5, 13), true, Vec3(0, 0, 4));
  }
  add_joint(&s, "LowerBack", "Hips", Vec3(0, 3, -1));
  add_joint(&s, "Spine", "LowerBack", Vec3(0, 12, 0));
  add_joint(&s, "Spine1", "Spine", Vec3(0, 13, 1));
  add_joint(&s, "Neck", "Spine1", Vec3(0, 15, 0));
  add_joint(&s, "Neck1", "Neck", Vec3(0, 5, 1));
  add_joint(&s, "Head", "Neck1", Vec3(0, 6, 0), true, Vec3(0, 15, 0));
  for (const char* side : {"L", "R"}) {
    const bool left = side[0] == 'L';
    const std::string pre = left ? "Left" : "Right";
    const float x = left ? 1.0f : -1.0f;
    add_joint(&s, pre + "Shoulder", "Spine1", Vec3(x * 4, 12, 0));
    add_joint(&s, pre + "Arm", pre + "Shoulder", Vec3(x * 14, -1, 0));
    add_joint(&s, pre + "ForeArm", pre + "Arm", Vec3(x * 27 * a, -27 * a, 0));
    add_joint(&s, pre + "Hand", pre + "ForeArm", Vec3(x * 25 * a, -25 * a, 0));
    add_joint(&s, pre + "FingerBase", pre + "Hand", Vec3(x * 3, -3, 0));
    add_joint(&s, pre + "HandIndex1", pre + "FingerBase", Vec3(x * 3, -3, 0), true, Vec3(x * 2, -2, 0));
    add_joint(&s, std::string(side) + "Thumb", pre + "Hand", Vec3(x * 2, -2, 2), true, Vec3(x, -1, 2));
  }
  return s;
}

std::vector<Quat> global_rotations(const Clip& c, int f) {
  std::vector<Quat> g(c.num_joints());
  std::vector<Vec3> p(c.num_joints());
  forward_kinematics(c.skeleton, c.frame_rotations(f), c.root_positions[f], p.data(), g.data());
  return g;
}

TEST(JointNames, ToolsNamingSchemesMapToBodyParts) {
  const std::vector<std::pair<std::string, BodyPart>> names = {
      {"mixamorig:LeftForeArm", BodyPart::kLowerArmL},
      {"upper_arm.R", BodyPart::kUpperArmR},
      {"DEF-thigh.L", BodyPart::kUpperLegL},
      {"LeftUpLeg", BodyPart::kUpperLegL},
      {"RightToeBase", BodyPart::kToesR},
      {"Toes_L", BodyPart::kToesL},
      {"l_clavicle", BodyPart::kShoulderL},
      {"calf_r", BodyPart::kLowerLegR},
      {"LHipJoint", BodyPart::kNone},
      {"LThumb", BodyPart::kNone},
      {"Hips", BodyPart::kHips},
      {"pelvis", BodyPart::kHips}};
  for (const auto& [name, want] : names) {
    Skeleton s;
    add_joint(&s, name, "", Vec3(0));
    EXPECT_EQ(body_parts(s, nullptr)[0], want) << name;
  }
}

TEST(JointMap, CmuMapsToOurRigThroughNamesAndTheSpineChain) {
  const Clip ours = test::capture_walk();
  const Skeleton cmu = cmu_skeleton();
  ASSERT_EQ(cmu.num_joints(), 31);
  JointMap map;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(auto_joint_map(cmu, ours.skeleton, &map, &warnings, &error)) << error;
  const std::vector<std::pair<std::string, std::string>> want = {
      {"Hips", "Hips"},           {"Spine", "LowerBack"},
      {"Chest", "Spine1"},        {"Neck", "Neck"},
      {"Head", "Head"},           {"Shoulder_L", "LeftShoulder"},
      {"UpperArm_L", "LeftArm"},  {"LowerArm_L", "LeftForeArm"},
      {"Hand_L", "LeftHand"},     {"UpperLeg_R", "RightUpLeg"},
      {"LowerLeg_R", "RightLeg"}, {"Foot_R", "RightFoot"},
      {"Toes_R", "RightToeBase"}};
  for (const auto& [t, s] : want) {
    const int j = ours.skeleton.find(t);
    ASSERT_GE(j, 0) << t;
    ASSERT_GE(map.source_of[j], 0) << t;
    EXPECT_EQ(cmu.names[map.source_of[j]], s) << t;
  }
  for (int j = 0; j < ours.num_joints(); ++j) EXPECT_GE(map.source_of[j], 0) << ours.skeleton.names[j];

  // Bones named nothing we know: refused, naming what is missing.
  Skeleton bones;
  add_joint(&bones, "Bone", "", Vec3(0, 90, 0));
  add_joint(&bones, "Bone.001", "Bone", Vec3(0, -40, 0));
  EXPECT_FALSE(auto_joint_map(bones, ours.skeleton, &map, &warnings, &error));
  EXPECT_NE(error.find("hips"), std::string::npos) << error;
  EXPECT_NE(error.find("UpperLeg_L"), std::string::npos) << error;
}

TEST(JointMap, JsonRoundTripAndErrorsNameTheJoint) {
  const Clip ours = test::capture_walk();
  const Skeleton cmu = cmu_skeleton();
  JointMap map, back;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(auto_joint_map(cmu, ours.skeleton, &map, &warnings, &error)) << error;
  const std::string path = ::testing::TempDir() + "map_" + std::to_string(getpid()) + ".json";
  std::ofstream(path) << joint_map_json(cmu, ours.skeleton, map);
  ASSERT_TRUE(read_joint_map(path, cmu, ours.skeleton, &back, &error)) << error;
  EXPECT_EQ(back.source_of, map.source_of);
  std::ofstream(path) << "{\"map\": {\"Hips\": \"Pelvis\"}}";
  EXPECT_FALSE(read_joint_map(path, cmu, ours.skeleton, &back, &error));
  EXPECT_NE(error.find("Pelvis"), std::string::npos) << error;
  EXPECT_EQ(error.rfind(path, 0), 0u) << error;
  std::remove(path.c_str());
}

// The rotations travel in world space through the rest poses: every mapped
// CMU bone points where our rig's bone points, frame by frame, though the
// CMU arms rest 45 degrees lower and every bone has another length.
TEST(Retarget, MappedBonesPointWhereTheSourceBonesPoint) {
  const Clip ours = test::capture_walk();
  const Skeleton cmu = cmu_skeleton();
  JointMap map;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(auto_joint_map(ours.skeleton, cmu, &map, &warnings, &error)) << error;
  Clip on_cmu;
  ASSERT_TRUE(retarget_clip(ours, cmu, map, &on_cmu, &error)) << error;
  ASSERT_EQ(on_cmu.num_frames, ours.num_frames);
  const std::vector<Vec3> po = clip_joint_positions(ours), pc = clip_joint_positions(on_cmu);
  const int jo = ours.num_joints(), jc = cmu.num_joints();
  const std::vector<std::pair<std::string, std::string>> bones = {{"LeftArm", "LeftForeArm"},
                                                                  {"LeftForeArm", "LeftHand"},
                                                                  {"RightUpLeg", "RightLeg"},
                                                                  {"RightLeg", "RightFoot"},
                                                                  {"Spine1", "Neck"}};
  double worst = 0.0;
  for (int f = 0; f < ours.num_frames; f += 7) {
    for (const auto& [a, b] : bones) {
      const int ca = cmu.find(a), cb = cmu.find(b), oa = map.source_of[ca], ob = map.source_of[cb];
      const Vec3 dc = glm::normalize(pc[f * jc + cb] - pc[f * jc + ca]),
                 dor = glm::normalize(po[f * jo + ob] - po[f * jo + oa]);
      worst = std::max(worst, static_cast<double>(std::acos(std::clamp(glm::dot(dc, dor), -1.0f, 1.0f))));
    }
  }
  EXPECT_LT(worst * 180.0 / M_PI, 1.0);
  // Unmapped joints with nothing driven below keep their rest pose; those
  // between driven joints span them, along the source's bone from the
  // driven joint above to the one below.
  for (const char* j : {"LeftFingerBase", "LThumb"})
    EXPECT_LT(rotation_distance(on_cmu.frame_rotations(20)[cmu.find(j)], Quat(1, 0, 0, 0)), 1e-5f) << j;
  const int f = 20;
  for (const auto& [j, below, from, to] : {std::tuple{"LHipJoint", "LeftUpLeg", "Hips", "UpperLeg_L"},
                                           std::tuple{"Neck1", "Head", "Neck", "Head"}}) {
    const Vec3 dc = glm::normalize(pc[f * jc + cmu.find(below)] - pc[f * jc + cmu.find(j)]);
    const Vec3 dor = glm::normalize(po[f * jo + ours.skeleton.find(to)] - po[f * jo + ours.skeleton.find(from)]);
    EXPECT_LT(glm::degrees(std::acos(std::clamp(glm::dot(dc, dor), -1.0f, 1.0f))), 1.0f) << j;
  }
}

TEST(Retarget, OursToCmuAndBackIsWithinTwoDegreesAJoint) {
  const Clip ours = test::capture_walk();
  const Skeleton cmu = cmu_skeleton();
  JointMap there, back;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(auto_joint_map(ours.skeleton, cmu, &there, &warnings, &error)) << error;
  ASSERT_TRUE(auto_joint_map(cmu, ours.skeleton, &back, &warnings, &error)) << error;
  Clip on_cmu, again;
  ASSERT_TRUE(retarget_clip(ours, cmu, there, &on_cmu, &error)) << error;
  ASSERT_TRUE(retarget_clip(on_cmu, ours.skeleton, back, &again, &error)) << error;
  float worst = 0.0f;
  for (int f = 0; f < ours.num_frames; ++f) {
    const std::vector<Quat> a = global_rotations(ours, f), b = global_rotations(again, f);
    for (int j = 0; j < ours.num_joints(); ++j) worst = std::max(worst, rotation_distance(a[j], b[j]));
  }
  EXPECT_LT(worst * 180.0f / static_cast<float>(M_PI), 2.0f);
  for (int f = 0; f < ours.num_frames; ++f)
    EXPECT_LT(glm::length(again.root_positions[f] - ours.root_positions[f]), 0.01f) << f;
}

TEST(Retarget, TheRootPathScalesWithLegLength) {
  const Clip ours = test::capture_walk();
  const Skeleton tall = cmu_skeleton(1.25f), plain = cmu_skeleton(1.0f);
  // Thigh (2, -45, 0) and shin (0, -43, -3), scaled in y.
  auto legs = [](float s) { return std::hypot(2.0f, 45 * s) + std::hypot(43 * s, 3.0f); };
  EXPECT_NEAR(leg_length(plain), legs(1.0f), 1e-3);
  EXPECT_NEAR(leg_length(tall), legs(1.25f), 1e-3);
  // Our rig's rest pose holds the legs out sideways; their length is the same.
  EXPECT_NEAR(leg_length(ours.skeleton), 39.08f + 40.99f, 0.05f);
  JointMap map;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(auto_joint_map(ours.skeleton, tall, &map, &warnings, &error)) << error;
  Clip c;
  ASSERT_TRUE(retarget_clip(ours, tall, map, &c, &error)) << error;
  const float scale = leg_length(tall) / leg_length(ours.skeleton);
  const Vec3 stride_ours = ours.root_positions.back() - ours.root_positions.front();
  const Vec3 stride_tall = c.root_positions.back() - c.root_positions.front();
  EXPECT_NEAR(glm::length(stride_tall) / glm::length(stride_ours), scale, 1e-3);
  EXPECT_GT(scale, 1.1f);
}

}  // namespace
}  // namespace mofa

// `mofa retarget` end to end: a capture clip onto the CMU-style rig and back
// as BVH and glTF, the map written and read back; onto rigs whose names
// follow no known scheme (Khronos' RiggedFigure, ours renamed) by their
// shape; refusals named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "bvh/bvh.h"
#include "character/import_character.h"
#include "mofa_cli.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class RetargetCli : public ::testing::Test {
 protected:
  void SetUp() override {
    mofa_ = test::mofa_binary();
    if (!fs::exists(mofa_)) GTEST_SKIP() << "no mofa binary at " << mofa_;
    dir_ = fs::temp_directory_path() / ("mofa_retarget_cli_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  test::CliRun mofa(const std::string& args) const { return test::run_mofa(mofa_, args); }
  std::string out(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  const std::string walk_ = std::string(MOFA_TEST_DATA) + "/editor/walk.bvh";
  const std::string rig_ = std::string(MOFA_TEST_DATA) + "/rigs/cmu_style.bvh";
  fs::path mofa_, dir_;
};

TEST_F(RetargetCli, OntoTheCmuRigAndBack) {
  test::CliRun r = mofa("retarget " + walk_ + " --to " + rig_ + " --out " + out("on_cmu.bvh") + " --write-map " +
                        out("map.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  Clip on_cmu, source;
  std::string error;
  ASSERT_TRUE(load_bvh_clip((dir_ / "on_cmu.bvh").string(), &on_cmu, &error)) << error;
  ASSERT_TRUE(load_bvh_clip(walk_, &source, &error)) << error;
  EXPECT_EQ(on_cmu.num_joints(), 31);
  EXPECT_EQ(on_cmu.num_frames, source.num_frames);
  EXPECT_NE(r.output.find("21 of 31 joints driven"), std::string::npos) << r.output;

  // Back with the written map's reverse found by names; and as glTF.
  r = mofa("retarget " + out("on_cmu.bvh") + " --to " + walk_ + " --out " + out("back.glb"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_GT(fs::file_size(dir_ / "back.glb"), 1000u);
  r = mofa("retarget " + walk_ + " --to " + rig_ + " --map " + out("map.json") + " --out " + out("again.bvh"));
  ASSERT_EQ(r.status, 0) << r.output;
}

// A clip of the CMU-style rig keys a generation (retargeted onto the
// model's skeleton first) and the result is written on that rig.
TEST_F(RetargetCli, SampleFromAForeignClipOntoItsRig) {
  const std::string foreign = std::string(MOFA_TEST_DATA) + "/rigs/walk_cmu.bvh";
  const test::CliRun r = mofa("sample --from-bvh " + foreign + " --keys 3 --steps 4 --rig " + rig_ + " --out " +
                              out("generated.bvh"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("31 joints retargeted onto the model's 21"), std::string::npos) << r.output;
  Clip c;
  std::string error;
  ASSERT_TRUE(load_bvh_clip((dir_ / "generated.bvh").string(), &c, &error)) << error;
  EXPECT_EQ(c.num_joints(), 31);
  EXPECT_EQ(c.num_frames, 40);  // 60 frames at 30 fps -> 40 at 20
}

TEST_F(RetargetCli, RefusalsNameTheFileOrTheJoints) {
  const std::string two_bones = (dir_ / "bones.bvh").string();
  std::ofstream(two_bones) << "HIERARCHY\nROOT Bone\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition "
                              "Zrotation Xrotation Yrotation\n JOINT Bone.001\n {\n  OFFSET 0 -40 0\n  CHANNELS 3 "
                              "Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -40 0\n  }\n }\n}\n"
                              "MOTION\nFrames: 1\nFrame Time: 0.05\n0 90 0 0 0 0 0 0 0\n";
  test::CliRun r = mofa("retarget '" + two_bones + "' --to " + walk_ + " --out " + out("x.bvh"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("hips"), std::string::npos) << r.output;
  r = mofa("retarget /no/such.bvh --to " + walk_ + " --out " + out("x.bvh"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("/no/such.bvh"), std::string::npos) << r.output;
  EXPECT_EQ(mofa("retarget " + walk_ + " --out " + out("x.bvh")).status, 2);  // --to is required
}

// Onto RiggedFigure (torso_joint_1, leg_joint_L_1, ...: by its shape),
// every joint driven, and back onto our rig: its limbs within 5 degrees
// (p95) of the walk's, through two BVH files.
TEST_F(RetargetCli, OntoRiggedFigureByItsShapeAndBack) {
  const std::string figure = std::string(MOFA_TEST_DATA) + "/characters/RiggedFigure.glb";
  test::CliRun r = mofa("retarget " + walk_ + " --to " + figure + " --out " + out("on_figure.bvh"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("19 of 19 joints driven"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("found by the hierarchy"), std::string::npos) << r.output;
  EXPECT_EQ(mofa("retarget " + walk_ + " --to " + figure + " --out " + out("on_figure.glb")).status, 0);
  {  // Laid against our rig standing, not its rest pose: its legs and feet face the way it walks (the
     // right leg and both feet came out turned back to front), as the editor's (CharacterOnRig).
    Clip walk, on;
    Character body;
    std::vector<std::string> notes;
    std::string error;
    ASSERT_TRUE(load_bvh_clip(walk_, &walk, &error)) << error;
    ASSERT_TRUE(load_bvh_clip((dir_ / "on_figure.bvh").string(), &on, &error)) << error;
    ASSERT_TRUE(load_character(figure, &body, &notes, &error)) << error;
    const Vec3 ahead = walk.root_positions.back() - walk.root_positions.front();
    const Vec3 dir = glm::normalize(Vec3(ahead.x, 0.0f, ahead.z));
    const int J = on.num_joints();
    std::vector<Vec3> p(J);
    std::vector<Quat> r(J);
    for (int f = 0; f < on.num_frames; f += 5) {
      forward_kinematics(on.skeleton, on.frame_rotations(f), on.root_positions[f], p.data(), r.data());
      for (const char* name : {"leg_joint_L_1", "leg_joint_R_1", "leg_joint_L_2", "leg_joint_R_2", "leg_joint_L_3",
                               "leg_joint_R_3"}) {
        const int j = on.skeleton.find(name), b = body.skeleton.find(name);
        ASSERT_GE(std::min(j, b), 0) << name;
        const Vec3 front = r[j] * glm::inverse(body.bind_rotations[b]) * Vec3(0, 0, 1);
        EXPECT_GT(glm::dot(front, dir), 0.5f) << name << " at frame " << f;
      }
    }
  }
  r = mofa("retarget " + out("on_figure.bvh") + " --to " + walk_ + " --out " + out("back.bvh"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("19 of 21 joints driven"), std::string::npos) << r.output;  // no shoulders there
  Clip walk, back;
  std::string error;
  ASSERT_TRUE(load_bvh_clip(walk_, &walk, &error)) << error;
  ASSERT_TRUE(load_bvh_clip((dir_ / "back.bvh").string(), &back, &error)) << error;
  ASSERT_EQ(back.num_frames, walk.num_frames);
  const std::vector<Vec3> pa = clip_joint_positions(walk), pb = clip_joint_positions(back);
  const int J = walk.num_joints();
  std::vector<float> angles;
  for (int f = 0; f < walk.num_frames; ++f)
    for (const char* side : {"_L", "_R"})
      for (const auto& [a, b] : {std::pair{"UpperArm", "LowerArm"}, std::pair{"LowerArm", "Hand"},
                                 std::pair{"UpperLeg", "LowerLeg"}, std::pair{"LowerLeg", "Foot"},
                                 std::pair{"Foot", "Toes"}}) {
        const int i = walk.skeleton.find(a + std::string(side)), k = walk.skeleton.find(b + std::string(side));
        const Vec3 da = glm::normalize(pa[f * J + k] - pa[f * J + i]), db = glm::normalize(pb[f * J + k] - pb[f * J + i]);
        angles.push_back(glm::degrees(std::acos(std::clamp(glm::dot(da, db), -1.0f, 1.0f))));
      }
  std::sort(angles.begin(), angles.end());
  EXPECT_LT(angles[angles.size() * 95 / 100], 5.0f);
}

// Our rig with its joints renamed to nonsense maps by its shape, as the
// clip and as the rig (its rest pose holds the limbs every which way: its
// first frame tells its sides); a rig with no legs is refused, naming them.
TEST_F(RetargetCli, RenamedRigByItsShapeAndALeglessRigRefused) {
  Clip walk;
  std::string error;
  ASSERT_TRUE(load_bvh_clip(walk_, &walk, &error)) << error;
  for (int j = 0; j < walk.num_joints(); ++j) walk.skeleton.names[j] = "n" + std::to_string(j * 5 % 21) + "q";
  const std::string renamed = (dir_ / "renamed.bvh").string();
  ASSERT_TRUE(write_bvh_file(renamed, walk, &error)) << error;
  test::CliRun r = mofa("retarget '" + renamed + "' --to " + walk_ + " --out " + out("a.bvh"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("21 of 21 joints driven"), std::string::npos) << r.output;
  r = mofa("retarget " + walk_ + " --to '" + renamed + "' --out " + out("b.bvh"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("21 of 21 joints driven"), std::string::npos) << r.output;

  const std::string legless = (dir_ / "legless.bvh").string();
  std::ofstream(legless) << "HIERARCHY\nROOT a\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition "
                            "Zrotation Xrotation Yrotation\n JOINT b\n {\n  OFFSET 0 40 0\n  CHANNELS 3 "
                            "Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 40 0\n  }\n }\n}\n"
                            "MOTION\nFrames: 1\nFrame Time: 0.05\n0 90 0 0 0 0 0 0 0\n";
  r = mofa("retarget " + walk_ + " --to '" + legless + "' --out " + out("c.bvh"));
  EXPECT_EQ(r.status, 1) << r.output;
  for (const char* what : {"hips", "upper_leg.L", "spine", "target", "legless.bvh"})
    EXPECT_NE(r.output.find(what), std::string::npos) << what << ": " << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "c.bvh"));
}

}  // namespace
}  // namespace mofa

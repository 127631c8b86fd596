// `mofa retarget` end to end: a capture clip onto the CMU-style rig and back
// as BVH and glTF, the map written and read back, refusals named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "bvh/bvh.h"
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

}  // namespace
}  // namespace mofa

// The keyframe request file (docs/file-formats.md, "Keyframe request
// (.json)"): every field read, poses inline or from a BVH, and an error that
// names the file and the field for each kind of malformed input.
#include "model/request_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bvh/bvh.h"
#include "clip/heading.h"
#include "clip_fixtures.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class RequestFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mofa_request_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // A BVH of the test rig; its loaded skeleton is "the model's".
    const Clip clip = test::random_clip(test::world_aligned_skeleton(), 5, 21);
    std::string error;
    ASSERT_TRUE(write_bvh_file((dir_ / "poses.bvh").string(), clip, &error)) << error;
    ASSERT_TRUE(load_bvh_clip((dir_ / "poses.bvh").string(), &poses_, &error)) << error;
    skeleton_ = poses_.skeleton;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text) {
    const std::string path = (dir_ / "request.json").string();
    std::ofstream(path) << text;
    return path;
  }
  nlohmann::json identity_rotations() const {
    nlohmann::json r = nlohmann::json::array();
    for (int j = 0; j < skeleton_.num_joints(); ++j) r.push_back({1, 0, 0, 0});
    return r;
  }

  fs::path dir_;
  Clip poses_;
  Skeleton skeleton_;
};

TEST_F(RequestFileTest, ReadsEveryField) {
  nlohmann::json rot = identity_rotations();
  rot[2] = {0, 0, 2, 0};  // any length; normalised
  const nlohmann::json j = {
      {"frames", 80},
      {"sampler", "ddim"},
      {"steps", 20},
      {"seed", 18446744073709551615ull},
      {"candidates", 3},
      {"exact_keyframes", false},
      {"path",
       {{{"frame", 0}, {"x", 1.5}, {"z", -2}},
        {{"frame", 79}, {"x", 0}, {"z", 300}, {"y", 92}, {"heading", 0.25}}}},
      {"keyframes",
       {{{"frame", 0}, {"rotations", rot}, {"root", {0, 90, 0}}},
        {{"frame", 40},
         {"pose", {{"bvh", "poses.bvh"}, {"frame", 3}}},
         {"heading", 1.0},
         {"root", {5, 91, 150}}},
        {{"frame", 79}, {"pose", {{"bvh", (dir_ / "poses.bvh").string()}, {"frame", 4}}}}}}};
  GenerateRequest r;
  std::string error;
  ASSERT_TRUE(read_request_file(write(j.dump(2)), skeleton_, &r, &error)) << error;
  EXPECT_EQ(r.frames, 80);
  EXPECT_EQ(r.sampler, "ddim");
  EXPECT_EQ(r.steps, 20);
  EXPECT_EQ(r.seed, 18446744073709551615ull);
  EXPECT_EQ(r.candidates, 3);
  EXPECT_FALSE(r.exact_keyframes);
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_EQ(r.path[0].x, 1.5f);
  EXPECT_FALSE(r.path[0].has_height || r.path[0].has_heading);
  EXPECT_TRUE(r.path[1].has_height && r.path[1].has_heading);
  EXPECT_EQ(r.path[1].y, 92.0f);
  EXPECT_EQ(r.path[1].heading, 0.25f);
  ASSERT_EQ(r.keyframes.size(), 3u);
  EXPECT_TRUE(r.keyframes[0].has_root);
  EXPECT_EQ(r.keyframes[0].root_position, Vec3(0, 90, 0));
  EXPECT_TRUE(same_rotation(r.keyframes[0].local_rotations[2], Quat(0, 0, 1, 0)));
  // A BVH pose: the file's rotations, turned to the asked heading.
  const Keyframe& k = r.keyframes[1];
  EXPECT_EQ(k.root_position, Vec3(5, 91, 150));
  EXPECT_NEAR(heading_of(skeleton_, heading_axis(skeleton_), k.local_rotations.data()), 1.0f, 1e-5f);
  for (int j = 1; j < skeleton_.num_joints(); ++j)
    EXPECT_EQ(k.local_rotations[j], poses_.frame_rotations(3)[j]);
  // No root: the position and heading are free.
  EXPECT_FALSE(r.keyframes[2].has_root);
  for (int j = 0; j < skeleton_.num_joints(); ++j) {
    EXPECT_EQ(r.keyframes[2].local_rotations[j], poses_.frame_rotations(4)[j]);
  }
}

TEST_F(RequestFileTest, PartialKeysByJointNamesOrABodyPart) {
  const nlohmann::json rot = identity_rotations();
  const nlohmann::json j = {
      {"path_fit_seconds", 0.5},
      {"keyframes",
       {{{"frame", 0}, {"rotations", rot}, {"joints", {"RightForeArm", "RightArm", "RightArm"}}},
        {{"frame", 5}, {"rotations", rot}, {"joints", "legs"}},
        {{"frame", 9}, {"rotations", rot}}}}};
  GenerateRequest r;
  std::string error;
  ASSERT_TRUE(read_request_file(write(j.dump()), skeleton_, &r, &error)) << error;
  EXPECT_EQ(r.path_fit_seconds, 0.5f);
  ASSERT_EQ(r.keyframes.size(), 3u);
  EXPECT_EQ(r.keyframes[0].joints, (std::vector<int>{skeleton_.find("RightArm"), skeleton_.find("RightForeArm")}));
  EXPECT_FALSE(r.keyframes[0].has_root);
  EXPECT_EQ(r.keyframes[1].joints.size(), 8u);  // both legs, thigh to toe
  for (int jt : r.keyframes[1].joints) {
    const std::string& n = skeleton_.names[jt];
    EXPECT_TRUE(n.find("Leg") != std::string::npos || n.find("Foot") != std::string::npos ||
                n.find("Toe") != std::string::npos)
        << n;
  }
  EXPECT_TRUE(r.keyframes[2].joints.empty());
  const struct {
    nlohmann::json joints;
    const char* expect;
  } bad[] = {{"tail", "keyframes[0].joints: \"tail\" is not a body part"},
             {nlohmann::json::array({"Wing"}), "keyframes[0].joints[0]: \"Wing\": the skeleton has no such joint"},
             {nlohmann::json::array({3}), "keyframes[0].joints[0]: expected a joint name"},
             {nlohmann::json::array(), "keyframes[0].joints: expected joint names"}};
  for (const auto& c : bad) {
    const nlohmann::json k = {{"keyframes", {{{"frame", 0}, {"rotations", rot}, {"joints", c.joints}}}}};
    EXPECT_FALSE(read_request_file(write(k.dump()), skeleton_, &r, &error));
    EXPECT_NE(error.find(c.expect), std::string::npos) << error;
  }
  const nlohmann::json rooted = {
      {"keyframes", {{{"frame", 0}, {"rotations", rot}, {"joints", "arms"}, {"root", {0, 90, 0}}}}}};
  EXPECT_FALSE(read_request_file(write(rooted.dump()), skeleton_, &r, &error));
  EXPECT_NE(error.find("keyframes[0].root: a partial key"), std::string::npos) << error;
}

TEST_F(RequestFileTest, DefaultsForAnEmptyRequest) {
  GenerateRequest r;
  std::string error;
  ASSERT_TRUE(read_request_file(write("{}"), skeleton_, &r, &error)) << error;
  const GenerateRequest d;
  EXPECT_EQ(r.frames, d.frames);
  EXPECT_EQ(r.sampler, d.sampler);
  EXPECT_EQ(r.steps, d.steps);
  EXPECT_EQ(r.seed, d.seed);
  EXPECT_TRUE(r.exact_keyframes);
  EXPECT_TRUE(r.keyframes.empty() && r.path.empty());
}

TEST_F(RequestFileTest, ErrorsNameTheFileAndTheField) {
  const std::string rot = identity_rotations().dump();
  struct Case {
    std::string text;
    std::string expect;
  };
  const Case cases[] = {
      {"{\"frames\": 10,\n \"steps\": }", "not valid JSON"},
      {"{\"frames\": 10,\n \"steps\": }", "line 2"},
      {"[1, 2]", "(top level): expected a JSON object"},
      {"{\"frame\": 10}", "frame: unknown field"},
      {"{\"frames\": 10.5}", "frames: expected an integer, got 10.5"},
      {"{\"frames\": 1e12}", "frames: expected an integer"},
      {"{\"seed\": -3}", "seed: expected a non-negative integer, got -3"},
      {"{\"sampler\": 3}", "sampler: expected a string"},
      {"{\"exact_keyframes\": 1}", "exact_keyframes: expected true or false"},
      {"{\"path\": {}}", "path: expected an array of points"},
      {"{\"path\": [{\"frame\": 0, \"x\": 1}]}", "path[0].z: missing"},
      {"{\"path\": [{\"frame\": 0, \"x\": 1, \"z\": \"a\"}]}", "path[0].z: expected a number, got \"a\""},
      {"{\"path\": [{\"frame\": 0, \"x\": 1, \"z\": 2, \"h\": 1}]}", "path[0].h: unknown field"},
      {"{\"keyframes\": [{\"rotations\": " + rot + "}]}", "keyframes[0].frame: missing"},
      {"{\"keyframes\": [{\"frame\": 1}]}", "keyframes[0]: give exactly one of \"rotations\" and \"pose\""},
      {"{\"keyframes\": [{\"frame\": 1, \"rotations\": [[1, 0, 0, 0]]}]}",
       "keyframes[0].rotations: expected 21 quaternions [w, x, y, z]"},
      {"{\"keyframes\": [{\"frame\": 1, \"rotations\": " +
           nlohmann::json(std::vector<std::vector<float>>(21, std::vector<float>{0, 0, 0, 0})).dump() + "}]}",
       "keyframes[0].rotations[0]: a zero quaternion (Hips)"},
      {"{\"keyframes\": [{\"frame\": 1, \"rotations\": " + rot + ", \"root\": [1, 2]}]}",
       "keyframes[0].root: expected [x, y, z]"},
      {"{\"keyframes\": [{\"frame\": 1, \"pose\": {\"bvh\": \"missing.bvh\", \"frame\": 0}}]}",
       "keyframes[0].pose.bvh: "},
      {"{\"keyframes\": [{\"frame\": 1, \"pose\": {\"bvh\": \"missing.bvh\", \"frame\": 0}}]}",
       "missing.bvh"},
      {"{\"keyframes\": [{\"frame\": 1, \"pose\": {\"bvh\": \"poses.bvh\", \"frame\": 5}}]}",
       "keyframes[0].pose.frame: 5 out of range [0, 5) of poses.bvh"},
      {"{\"keyframes\": [{\"frame\": 1, \"pose\": {\"bvh\": \"poses.bvh\"}}]}",
       "keyframes[0].pose.frame: missing"},
      {"{\"keyframes\": [{\"frame\": 1, \"pose\": {\"file\": \"poses.bvh\", \"frame\": 0}}]}",
       "keyframes[0].pose.file: unknown field"},
  };
  for (const Case& c : cases) {
    const std::string path = write(c.text);
    GenerateRequest r;
    r.frames = 77;
    std::string error;
    EXPECT_FALSE(read_request_file(path, skeleton_, &r, &error)) << c.text;
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "got: " << error << "\nwanted: " << c.expect;
    EXPECT_EQ(r.frames, 77);  // untouched
  }
  std::string error;
  GenerateRequest r;
  EXPECT_FALSE(read_request_file((dir_ / "nope.json").string(), skeleton_, &r, &error));
  EXPECT_NE(error.find("nope.json: cannot open"), std::string::npos) << error;
}

TEST_F(RequestFileTest, BvhOfAnotherRigIsRefused) {
  Skeleton other = skeleton_;
  other.names[3] = "Ankle";
  GenerateRequest r;
  std::string error;
  const std::string path =
      write("{\"keyframes\": [{\"frame\": 1, \"pose\": {\"bvh\": \"poses.bvh\", \"frame\": 0}}]}");
  EXPECT_FALSE(read_request_file(path, other, &r, &error));
  EXPECT_NE(error.find("joint 3 is 'LeftFoot', the model's skeleton has 'Ankle' there"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace mofa

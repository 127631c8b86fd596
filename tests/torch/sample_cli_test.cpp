// `mofa sample` and `mofa bench sample` end to end, on a tiny random-weight
// model written by the test: same seed same bytes, exit codes (0 / 1 for a
// failure / 2 for a wrong command line) and messages that name the file.
// Runs the `mofa` binary that sits next to this test binary; skipped when it
// was not built.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "bvh/bvh.h"
#include "io/resources.h"
#include "mofa_cli.h"
#include "tiny_model.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

class SampleCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mofa_ = test::mofa_binary();
    if (!fs::exists(mofa_)) GTEST_SKIP() << "no mofa binary at " << mofa_;
    dir_ = fs::temp_directory_path() / ("mofa_sample_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // A 3 s walk-ish clip of the tiny rig at 30 fps.
    Clip clip;
    clip.skeleton = test::tiny_skeleton();
    clip.fps = 30.0f;
    clip.num_frames = 90;
    for (int f = 0; f < clip.num_frames; ++f) {
      const float t = f / 30.0f;
      clip.root_positions.push_back(Vec3(5.0f * std::sin(t), 90.0f + std::sin(4 * t), 100.0f * t));
      clip.rotations.push_back(quat_from_yaw(0.3f * std::sin(t)));
      clip.rotations.push_back(quat_from_axis_angle(Vec3(1, 0, 0), 0.5f * std::sin(4 * t)));
      clip.rotations.push_back(quat_from_axis_angle(Vec3(1, 0, 0), -0.5f * std::sin(4 * t)));
      clip.rotations.push_back(quat_from_axis_angle(Vec3(0, 0, 1), 0.1f * std::sin(2 * t)));
    }
    bvh_ = (dir_ / "walk.bvh").string();
    std::string error;
    ASSERT_TRUE(write_bvh_file(bvh_, clip, &error)) << error;
    Clip loaded;
    ASSERT_TRUE(load_bvh_clip(bvh_, &loaded, &error)) << error;
    TrainedModel m = test::tiny_model();
    m.config.max_frames = 120;  // the CLI's default length; the weights do not depend on it
    m.model = MofaModel(m.config);
    m.skeleton = loaded.skeleton;
    model_ = (dir_ / "tiny.mofa").string();
    ASSERT_TRUE(save_trained_model(model_, m, &error)) << error;
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  test::CliRun mofa(const std::string& args) const { return test::run_mofa(mofa_, args); }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }
  static std::string bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  fs::path mofa_, dir_;
  std::string bvh_, model_;
};

TEST_F(SampleCliTest, FromBvhSameSeedSameBytes) {
  const std::string common = "sample --model " + model_ + " --from-bvh " + bvh_ + " --keys 3 --steps 4 ";
  const CliRun a = mofa(common + "--seed 7 --out " + out("a.bvh"));
  ASSERT_EQ(a.status, 0) << a.output;
  EXPECT_NE(a.output.find("a.bvh: 4 joints, 60 frames, 20 fps"), std::string::npos) << a.output;
  ASSERT_EQ(mofa(common + "--seed 7 --out " + out("b.bvh")).status, 0);
  ASSERT_EQ(mofa(common + "--seed 8 --out " + out("c.bvh")).status, 0);
  EXPECT_EQ(bytes(out("a.bvh")), bytes(out("b.bvh")));
  EXPECT_NE(bytes(out("a.bvh")), bytes(out("c.bvh")));
  Clip clip;
  std::string error;
  ASSERT_TRUE(load_bvh_clip(out("a.bvh"), &clip, &error)) << error;
  EXPECT_EQ(clip.num_frames, 60);  // 90 frames at 30 fps -> 60 at 20
  // Frame 0 is a keyframe of the canonicalised clip: its root is at the origin.
  EXPECT_NEAR(clip.root_positions[0].x, 0.0f, 1e-3f);
  EXPECT_NEAR(clip.root_positions[0].z, 0.0f, 1e-3f);
}

TEST_F(SampleCliTest, KeysFile) {
  const std::string keys = out("keys.json");
  std::ofstream(keys) << nlohmann::json{
      {"frames", 30},
      {"steps", 3},
      {"seed", 5},
      {"path", {{{"frame", 19}, {"x", 0}, {"z", 200}}}},
      {"keyframes",
       {{{"frame", 0}, {"pose", {{"bvh", "walk.bvh"}, {"frame", 0}}}, {"root", {0, 90, 0}}, {"heading", 0}},
        {{"frame", 15},
         {"rotations",
          {{1, 0, 0, 0},
           {1, 0, 0, 0},
           {1, 0, 0, 0},
           {1, 0, 0, 0}}}}}}}.dump(1);
  const CliRun r = mofa("sample --model " + model_ + " --keys " + keys + " --out " + out("k.bvh"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("30 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 steps, seed 5, 2 keyframes"), std::string::npos) << r.output;
  // Command-line options override the file.
  const CliRun o = mofa("sample --model " + model_ + " --keys " + keys +
                        " --frames 20 --sampler ddim --steps 2 --seed 9 --out " + out("o.bvh"));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("20 frames, 20 fps, 0.950 s (ddim, 2 steps, seed 9"), std::string::npos)
      << o.output;

  std::ofstream(keys) << "{\"frames\": 30, \"keyframes\": [{\"frame\": 40, \"rotations\": "
                         "[[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0]]}]}";
  const CliRun bad = mofa("sample --model " + model_ + " --keys " + keys + " --out " + out("x.bvh"));
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find(keys + ": keyframes[0].frame: 40 out of range [0, 30)"), std::string::npos)
      << bad.output;
  std::ofstream(keys) << "{\"frames\": ";
  const CliRun broken = mofa("sample --model " + model_ + " --keys " + keys + " --out " + out("x.bvh"));
  EXPECT_EQ(broken.status, 1);
  EXPECT_NE(broken.output.find(keys + ": not valid JSON"), std::string::npos) << broken.output;
  EXPECT_FALSE(fs::exists(out("x.bvh")));
}

// The editor refused a path point past 10 km; `mofa sample` (and the Blender
// add-on, which runs it) sampled it.
TEST_F(SampleCliTest, APathPointPast10KmIsRefused) {
  const std::string keys = out("far.json");
  std::ofstream(keys) << nlohmann::json{
      {"frames", 30},
      {"steps", 2},
      {"path", {{{"frame", 0}, {"x", 0}, {"z", 0}}, {{"frame", 19}, {"x", 1e9}, {"z", 200}}}}}.dump(1);
  const CliRun r = mofa("sample --model " + model_ + " --keys " + keys + " --out " + out("far.bvh"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(keys + ": path[1].x: 1e+09 cm is more than 10 km from the origin"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out("far.bvh")));
}

TEST_F(SampleCliTest, FailuresExitOneUsageErrorsTwo) {
  // A truncated model.
  const std::string good = bytes(model_);
  const std::string cut = out("cut.mofa");
  std::ofstream(cut, std::ios::binary) << good.substr(0, good.size() / 3);
  const CliRun truncated = mofa("sample --model " + cut + " --from-bvh " + bvh_ + " --out " + out("x.bvh"));
  EXPECT_EQ(truncated.status, 1) << truncated.output;
  EXPECT_NE(truncated.output.find(cut), std::string::npos) << truncated.output;
  const CliRun sampler =
      mofa("sample --model " + model_ + " --from-bvh " + bvh_ + " --sampler euler --out " + out("x.bvh"));
  EXPECT_EQ(sampler.status, 1) << sampler.output;
  EXPECT_NE(sampler.output.find("sampler: unknown name 'euler'"), std::string::npos) << sampler.output;
  const CliRun too_long =
      mofa("sample --model " + model_ + " --from-bvh " + bvh_ + " --frames 61 --out " + out("x.bvh"));
  EXPECT_EQ(too_long.status, 1) << too_long.output;
  EXPECT_NE(too_long.output.find("walk.bvh: 60 frames at 20 fps, --frames asks for 61"), std::string::npos)
      << too_long.output;
  EXPECT_FALSE(fs::exists(out("x.bvh")));

  EXPECT_EQ(mofa("sample --model " + model_ + " --from-bvh " + bvh_).status, 2);  // no --out
  EXPECT_EQ(mofa("sample --from-bvh " + bvh_ + " --keys many --out " + out("x.bvh")).status, 2);
  const CliRun help = mofa("sample --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("usage: mofa sample"), std::string::npos);

  if (!fs::exists(shipped_model_path())) {
    const CliRun none = mofa("sample --from-bvh " + bvh_ + " --out " + out("x.bvh"));
    EXPECT_EQ(none.status, 1) << none.output;
    EXPECT_NE(none.output.find("no model at " + shipped_model_path() +
                               " (train one with mofa train or pass --model)"),
              std::string::npos)
        << none.output;
  }
}

TEST_F(SampleCliTest, BenchSampleReportsTheProtocolKeys) {
  const CliRun r = mofa("bench sample --model " + model_ + " --frames 16 --steps 3 --repeats 1 --threads 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const size_t start = r.output.rfind('\n', r.output.size() - 2);
  const nlohmann::json j = nlohmann::json::parse(r.output.substr(start + 1));
  for (const char* key :
       {"s_per_clip", "ms_per_step", "gflop_per_step", "achieved_gflops", "sgemm_peak_gflops"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_GT(j[key].get<double>(), 0.0) << key;
  }
  EXPECT_EQ(j["threads"], 1);
  EXPECT_EQ(j["preset"], "test");
  EXPECT_EQ(j["random_weights"], false);
  EXPECT_EQ(mofa("bench sample --preset huge").status, 2);
  EXPECT_EQ(mofa("bench sample --model " + out("none.mofa")).status, 1);
}

}  // namespace
}  // namespace mofa

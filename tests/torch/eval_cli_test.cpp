// `mofa eval` and `mofa eval-report` end to end on a folder of small BVH
// clips, a tiny random-weight model and a random-weight encoder written by
// the test: the JSON shape scripts read, the files next to it, what the
// interp baseline gives by construction, and errors that name the file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bvh/bvh.h"
#include "io/model_file_torch.h"
#include "model/motion_encoder_net.h"
#include "mofa_cli.h"
#include "tiny_model.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class EvalCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mofa_ = test::mofa_binary();
    if (!fs::exists(mofa_)) GTEST_SKIP() << "no mofa binary at " << mofa_;
    dir_ = fs::temp_directory_path() / ("mofa_eval_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "data");
    std::string error;
    for (int i = 0; i < 3; ++i) {
      Clip clip;
      clip.skeleton = test::tiny_skeleton();
      clip.fps = 20.0f;
      clip.num_frames = 40 + 10 * i;
      for (int f = 0; f < clip.num_frames; ++f) {
        const float t = f / 20.0f + i;
        clip.root_positions.push_back(Vec3(5.0f * std::sin(t), 90.0f, 80.0f * t));
        clip.rotations.push_back(quat_from_yaw(0.3f * std::sin(t)));
        clip.rotations.push_back(quat_from_axis_angle(Vec3(1, 0, 0), 0.5f * std::sin(4 * t)));
        clip.rotations.push_back(quat_from_axis_angle(Vec3(1, 0, 0), -0.5f * std::sin(4 * t)));
        clip.rotations.push_back(quat_from_axis_angle(Vec3(0, 0, 1), 0.1f * std::sin(2 * t)));
      }
      ASSERT_TRUE(
          write_bvh_file((dir_ / "data" / ("clip" + std::to_string(i) + ".bvh")).string(), clip, &error))
          << error;
      if (i == 0) {
        ASSERT_TRUE(load_bvh_clip((dir_ / "data/clip0.bvh").string(), &rig_, &error)) << error;
      }
    }
    TrainedModel m = test::tiny_model();
    m.config.max_frames = 120;
    m.model = MofaModel(m.config);
    m.skeleton = rig_.skeleton;
    ASSERT_TRUE(save_trained_model(out("tiny.mofa"), m, &error)) << error;
    EncoderConfig ec;
    ec.joints = 4, ec.d_model = 16, ec.layers = 1, ec.heads = 2, ec.ff = 32, ec.features = 8;
    MotionEncoderNet net(ec);
    const int channels = 4 * 6 + 6;
    ASSERT_TRUE(save_module(out("enc.mofa"), *net, encoder_config_to_json(ec),
                            std::vector<float>(channels, 0.0f), std::vector<float>(channels, 1.0f), false,
                            &error))
        << error;
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::pair<int, std::string> mofa(const std::string& args) const {
    test::CliRun r = test::run_mofa(mofa_, args);
    return {r.status, std::move(r.output)};
  }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }
  std::string common() const {
    return "eval --data " + out("data") + " --no-cache --k 1,3 --repeats 2 --steps 3 --encoder " +
           out("enc.mofa");
  }
  static nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  }

  fs::path mofa_, dir_;
  Clip rig_;
};

TEST_F(EvalCliTest, ModelAndBaselineWriteTheDocumentedShape) {
  auto [status, output] = mofa(common() + " --model " + out("tiny.mofa") + " --json " + out("model.json"));
  ASSERT_EQ(status, 0) << output;
  const nlohmann::json j = read_json(out("model.json"));
  EXPECT_EQ(j["windows"], 3);
  for (const char* k : {"1", "3"}) {
    for (const char* m : {"mpjpe", "kmpjpe", "traj_err", "traj_err_xz", "path_err", "diversity", "fid", "fs",
                          "stance", "js", "js_key", "mf"}) {
      ASSERT_TRUE(j["k"][k].contains(m)) << k << " " << m;
      EXPECT_TRUE(j["k"][k][m]["mean"].is_number());
      EXPECT_TRUE(j["k"][k][m]["std"].is_number());
    }
    EXPECT_GE(j["k"][k]["fid"]["mean"].get<double>(), 0.0);
    EXPECT_GT(j["k"][k]["diversity"]["mean"].get<double>(), 0.0) << "two samples of a random model differ";
  }
  for (const char* f : {"model.csv", "model.md", "model-mpjpe.png", "model-fid.png"})
    EXPECT_TRUE(fs::exists(out(f))) << f;

  std::tie(status, output) = mofa(common() + " --baseline interp --json " + out("interp.json"));
  ASSERT_EQ(status, 0) << output;
  const nlohmann::json b = read_json(out("interp.json"));
  EXPECT_EQ(b["method"], "interp");
  EXPECT_NEAR(b["k"]["3"]["kmpjpe"]["mean"].get<double>(), 0.0, 1e-3);
  EXPECT_NEAR(b["k"]["3"]["traj_err"]["mean"].get<double>(), 0.0, 1e-3);

  std::tie(status, output) =
      mofa("eval-report --out " + out("both") + " --k 3 " + out("model.json") + " " + out("interp.json"));
  ASSERT_EQ(status, 0) << output;
  EXPECT_NE(output.find("| interp | 3 |"), std::string::npos) << output;
  EXPECT_EQ(output.find("| interp | 1 |"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(out("both-mpjpe.png")));
}

TEST_F(EvalCliTest, UnpairedReportsNoMpjpe) {
  auto [status, output] = mofa(common() + " --baseline interp --unpaired --json " + out("u.json"));
  ASSERT_EQ(status, 0) << output;
  const nlohmann::json j = read_json(out("u.json"));
  EXPECT_FALSE(j["k"]["1"].contains("mpjpe"));
  EXPECT_TRUE(j["k"]["1"].contains("traj_err"));
}

TEST_F(EvalCliTest, ADrawnPathIsTheSplineThroughPointsTracedOffTheRoot) {
  // interp puts the root on the path it is sent: on the captured one Traj.err
  // is 0; on a drawn one (a spline through points every 2 s) it is not, while
  // the root stays on the drawn path itself (path_err 0).
  auto [status, output] = mofa(common() + " --baseline interp --drawn-path --drawn-every 2 --json " + out("d.json"));
  ASSERT_EQ(status, 0) << output;
  const nlohmann::json j = read_json(out("d.json"));
  EXPECT_GT(j["k"]["3"]["traj_err"]["mean"].get<double>(), 0.01);
  EXPECT_NEAR(j["k"]["3"]["path_err"]["mean"].get<double>(), 0.0, 1e-3);
  EXPECT_EQ(j["options"]["drawn_every_s"], 2.0);
  const double stance = j["real"]["stance"].get<double>();
  EXPECT_GE(stance, 0.0);
  EXPECT_LE(stance, 1.0);
  EXPECT_EQ(mofa(common() + " --baseline interp --drawn-every 2 --json " + out("x.json")).first, 2);
}

// The editor's own requests: every case measured, standing at the end counted.
TEST_F(EvalCliTest, EvalDrawnMeasuresTheEditorsRequests) {
  auto [status, output] =
      mofa("eval-drawn --model " + out("tiny.mofa") + " --seeds 1 --path-fit 0 --json " + out("drawn.json"));
  ASSERT_EQ(status, 0) << output;
  const nlohmann::json j = read_json(out("drawn.json"));
  ASSERT_GE(j["cases"].size(), 10u);
  for (const nlohmann::json& c : j["cases"]) {
    for (const char* m : {"stance", "fs", "js", "path_err", "still_end"}) ASSERT_TRUE(c[m].is_number()) << m;
    EXPECT_NEAR(c["path_err"].get<double>(), 0.0, 1e-2) << c["case"];  // imputed: on the drawn path
    EXPECT_GE(c["stance"].get<double>(), 0.0);
    EXPECT_LE(c["stance"].get<double>(), 1.0);
  }
  EXPECT_EQ(mofa("eval-drawn --model " + out("tiny.mofa") + " --seeds 0").first, 2);
}

TEST_F(EvalCliTest, BadInputsAreNamed) {
  std::ofstream(out("bad.mofa")) << "not a model";
  auto [status, output] = mofa(common() + " --model " + out("bad.mofa") + " --json " + out("x.json"));
  EXPECT_EQ(status, 1);
  EXPECT_NE(output.find("bad.mofa"), std::string::npos) << output;
  std::tie(status, output) = mofa("eval --data " + out("data") + " --no-cache --baseline interp --encoder " +
                                  out("bad.mofa") + " --json " + out("x.json"));
  EXPECT_EQ(status, 1);
  EXPECT_NE(output.find("bad.mofa"), std::string::npos) << output;
  std::tie(status, output) =
      mofa("eval --baseline interp --data " + out("nothing") + " --json " + out("x.json"));
  EXPECT_EQ(status, 1);
  EXPECT_NE(output.find("nothing"), std::string::npos) << output;
  EXPECT_EQ(mofa(common() + " --baseline interp --k 0 --json " + out("x.json")).first, 2);
  EXPECT_EQ(mofa(common() + " --baseline interp").first, 2);  // no --json
  EXPECT_EQ(mofa(common() + " --baseline knn --json " + out("x.json")).first, 2);
  EXPECT_FALSE(fs::exists(out("x.json")));
}

}  // namespace
}  // namespace mofa

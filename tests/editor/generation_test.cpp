// The editor's background generation on a tiny random model: results,
// progress, cancellation and errors arrive through the polling API.
#include "generation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "../torch/tiny_model.h"
#include "document/document_request.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class GenerationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() / ("mofa_gen_" + std::to_string(getpid()) + ".mofa")).string();
    TrainedModel m = test::tiny_model();
    std::string error;
    ASSERT_TRUE(save_trained_model(path_, m, &error)) << error;
  }
  void TearDown() override { fs::remove(path_); }
  static void wait(const Generation& g) {
    for (int i = 0; i < 6000 && g.running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::string path_;
};

TEST_F(GenerationTest, ResultsArriveOnceWithProgress) {
  Generation g(path_);
  GenerateRequest r;
  r.frames = 24;
  r.steps = 6;
  r.candidates = 2;
  ASSERT_TRUE(g.start(r));
  EXPECT_FALSE(g.start(r));  // one job at a time
  wait(g);
  EXPECT_EQ(g.step(), 6);
  std::vector<Clip> clips;
  std::string error;
  ASSERT_TRUE(g.take_result(&clips, &error)) << error;
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].num_frames, 24);
  EXPECT_FALSE(g.take_result(&clips, &error));  // handed out once
  EXPECT_TRUE(error.empty());
  // The model stays loaded: a second job works too.
  ASSERT_TRUE(g.start(r));
  wait(g);
  EXPECT_TRUE(g.take_result(&clips, &error)) << error;
}

TEST_F(GenerationTest, CancelStopsBetweenSteps) {
  Generation g(path_);
  GenerateRequest r;
  r.frames = 48;
  r.steps = 1000;
  r.sampler = "ddpm";
  ASSERT_TRUE(g.start(r));
  while (g.running() && g.step() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  g.cancel();
  wait(g);
  EXPECT_LT(g.step(), 1000);
  std::vector<Clip> clips;
  std::string error;
  EXPECT_FALSE(g.take_result(&clips, &error));
  EXPECT_EQ(error, "cancelled");
}

TEST_F(GenerationTest, ErrorsComeBackAsText) {
  Generation missing("/no/such/model.mofa");
  GenerateRequest r;
  r.frames = 24;
  ASSERT_TRUE(missing.start(r));
  wait(missing);
  std::vector<Clip> clips;
  std::string error;
  EXPECT_FALSE(missing.take_result(&clips, &error));
  EXPECT_NE(error.find("/no/such/model.mofa"), std::string::npos) << error;

  Generation g(path_);
  r.frames = 500;  // longer than the model's 48
  ASSERT_TRUE(g.start(r));
  wait(g);
  EXPECT_FALSE(g.take_result(&clips, &error));
  EXPECT_NE(error.find("frames"), std::string::npos) << error;
}

TEST(DocumentRequest, CarriesTheDocument) {
  DocumentData d;
  d.settings.frames = 80;
  d.settings.seed = 9;
  d.settings.sampler = "ddim";
  d.settings.steps = 12;
  d.settings.candidates = 3;
  d.settings.exact_keyframes = false;
  Keyframe k;
  k.frame = 10;
  d.keys.push_back(k);
  PathPoint p;
  p.frame = 5;
  p.x = 3;
  d.path.push_back(p);
  const GenerateRequest r = request_from_document(d);
  EXPECT_EQ(r.frames, 80);
  EXPECT_EQ(r.seed, 9u);
  EXPECT_EQ(r.sampler, "ddim");
  EXPECT_EQ(r.steps, 12);
  EXPECT_EQ(r.candidates, 3);
  EXPECT_FALSE(r.exact_keyframes);
  ASSERT_EQ(r.keyframes.size(), 1u);
  EXPECT_EQ(r.keyframes[0].frame, 10);
  ASSERT_EQ(r.path.size(), 1u);
  EXPECT_EQ(r.path[0], p);
}

}  // namespace
}  // namespace mofa

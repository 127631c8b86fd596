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
#include "ui_generate.h"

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
  g.submit(r);
  wait(g);
  EXPECT_EQ(g.step(), 6);
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  ASSERT_TRUE(g.take_result(&clips, &contacts, &error)) << error;
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].num_frames, 24);
  EXPECT_FALSE(g.take_result(&clips, &contacts, &error));  // handed out once
  EXPECT_TRUE(error.empty());
  // The model stays loaded: a second job works too.
  g.submit(r);
  wait(g);
  EXPECT_TRUE(g.take_result(&clips, &contacts, &error)) << error;
}

TEST_F(GenerationTest, CancelStopsBetweenSteps) {
  Generation g(path_);
  GenerateRequest r;
  r.frames = 48;
  r.steps = 1000;
  r.sampler = "ddpm";
  g.submit(r);
  while (g.running() && g.step() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  g.cancel();
  wait(g);
  EXPECT_LT(g.step(), 1000);
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  EXPECT_FALSE(g.take_result(&clips, &contacts, &error));
  EXPECT_EQ(error, "cancelled");
}

// A job submitted while one runs waits and starts on the worker when that one
// ends, with no poll between; a newer one replaces it, and a result nobody
// took before a newer job ended is dropped: the newest wins.
TEST_F(GenerationTest, AWaitingJobStartsWhenTheRunningOneEndsAndTheNewestWins) {
  Generation g(path_);
  GenerateRequest slow, quick;
  slow.frames = 48, slow.steps = 300, slow.sampler = "ddpm";
  quick.frames = 24, quick.steps = 5;
  auto inputs = [](uint64_t id) {
    auto in = std::make_shared<JobInputs>();
    in->id = id;
    return in;
  };
  g.submit(slow, inputs(1));
  g.submit(quick, inputs(2));
  quick.frames = 32;
  g.submit(quick, inputs(3));  // replaces 2, which never runs
  ASSERT_TRUE(g.running());
  wait(g);
  EXPECT_EQ(g.steps(), 5);
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  std::shared_ptr<const JobInputs> in;
  ASSERT_TRUE(g.take_result(&clips, &contacts, &error, &in)) << error;
  ASSERT_TRUE(in);
  EXPECT_EQ(in->id, 3u);
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips[0].num_frames, 32);
  EXPECT_FALSE(g.take_result(&clips, &contacts, &error, &in));  // 1's was dropped when 3 ended

  // Cancel stops the running job and drops the waiting one.
  g.submit(slow, inputs(4));
  g.submit(quick, inputs(5));
  while (g.running() && g.step() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  g.cancel();
  wait(g);
  EXPECT_FALSE(g.take_result(&clips, &contacts, &error, &in));
  EXPECT_EQ(error, "cancelled");
  ASSERT_TRUE(in);
  EXPECT_EQ(in->id, 4u);
}

TEST_F(GenerationTest, ErrorsComeBackAsText) {
  Generation missing("/no/such/model.mofa");
  GenerateRequest r;
  r.frames = 24;
  missing.submit(r);
  wait(missing);
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  EXPECT_FALSE(missing.take_result(&clips, &contacts, &error));
  EXPECT_NE(error.find("/no/such/model.mofa"), std::string::npos) << error;

  Generation g(path_);
  r.frames = kMaxRequestFrames + 1;  // longer than a request may be
  g.submit(r);
  wait(g);
  EXPECT_FALSE(g.take_result(&clips, &contacts, &error));
  EXPECT_NE(error.find("frames"), std::string::npos) << error;
}

// A drag's previews run the preview model, everything else the main one;
// with no preview model given both run the main one.
TEST_F(GenerationTest, PreviewsRunThePreviewModel) {
  GenerateRequest r;
  r.frames = 24;
  r.steps = 2;
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  Generation g(path_, "/no/such/preview.mofa");
  g.submit(r, nullptr, /*preview=*/true);
  wait(g);
  EXPECT_FALSE(g.take_result(&clips, &contacts, &error));
  EXPECT_NE(error.find("/no/such/preview.mofa"), std::string::npos) << error;
  g.submit(r);
  wait(g);
  EXPECT_TRUE(g.take_result(&clips, &contacts, &error)) << error;

  Generation one(path_);
  one.submit(r, nullptr, /*preview=*/true);
  wait(one);
  EXPECT_TRUE(one.take_result(&clips, &contacts, &error)) << error;
}

// Live mode preloads the models; a Generate pressed meanwhile used to be
// refused ("Already generating"). Now it waits for them and runs.
TEST_F(GenerationTest, AJobSubmittedWhileTheModelsLoadRunsWhenTheyAre) {
  Generation g(path_, path_);
  g.preload();
  GenerateRequest r;
  r.frames = 24;
  r.steps = 2;
  g.submit(r);
  EXPECT_TRUE(g.running());
  wait(g);
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  EXPECT_TRUE(g.take_result(&clips, &contacts, &error)) << error;
  EXPECT_EQ(g.step(), 2);
}

// Regenerate range through the real sampler: the request keeps every frame
// outside the range as a key, the model meets them (to float rounding)
// and the splice makes them bitwise; inside, the motion is new.
TEST_F(GenerationTest, RegenerateRangeKeepsTheRestOfTheClip) {
  Generation g(path_);
  GenerateRequest r;
  r.frames = 40;
  r.steps = 6;
  g.submit(r);
  wait(g);
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  ASSERT_TRUE(g.take_result(&clips, &contacts, &error)) << error;
  DocumentData d;
  d.settings.frames = 40;
  d.settings.steps = 6;
  d.settings.seed = 2;  // other noise than the first clip's
  d.generated = std::make_shared<const Clip>(clips[0]);
  d.rig = std::make_shared<const Skeleton>(clips[0].skeleton);
  Keyframe inside = keyframe_from_clip(clips[0], 20);
  inside.local_rotations[1] = Quat(0.0f, 1.0f, 0.0f, 0.0f);  // a key the range must meet
  d.keys = {keyframe_from_clip(clips[0], 5), inside};
  PathPoint p;
  p.frame = 25, p.x = 30.0f;
  d.path = {p};
  d.settings.stand_at_end = false;  // the one path point only

  GenerateRequest range;
  int offset = -1;
  ASSERT_TRUE(range_request(d, 15, 28, &range, &offset, &error)) << error;
  EXPECT_EQ(offset, 0);  // 40 frames of context reach both ends of this 40-frame clip
  EXPECT_EQ(range.frames, 40);
  ASSERT_EQ(range.keyframes.size(), 40u - 14u + 1u);  // 26 kept frames and the key at 20
  EXPECT_EQ(range.keyframes[15].frame, 20);
  EXPECT_EQ(range.path.size(), 1u);
  EXPECT_TRUE(range.exact_keyframes);
  g.submit(range);
  wait(g);
  std::vector<Clip> fresh;
  ASSERT_TRUE(g.take_result(&fresh, &contacts, &error)) << error;
  const Clip& old = *d.generated;
  const int J = old.num_joints();
  double outside_err = 0.0, inside_change = 0.0;
  for (int f = 0; f < 40; ++f) {
    double e = glm::length(fresh[0].root_positions[f] - old.root_positions[f]);
    for (int j = 0; j < J; ++j)
      e += 1.0 - std::fabs(glm::dot(fresh[0].frame_rotations(f)[j], old.frame_rotations(f)[j]));
    double& worst = f < 15 || f > 28 ? outside_err : inside_change;
    worst = std::max(worst, e);
  }
  EXPECT_LT(outside_err, 1e-3);
  EXPECT_GT(inside_change, 1e-2);
  EXPECT_NEAR(std::fabs(glm::dot(fresh[0].frame_rotations(20)[1], inside.local_rotations[1])), 1.0, 1e-4);
  EXPECT_NEAR(fresh[0].root_positions[25].x, 30.0f, 1e-2f);
  const Clip spliced = splice_range(old, fresh[0], 15, 28, 0);
  for (int f = 0; f < 40; ++f) {
    const Clip& want = f < 15 || f > 28 ? old : fresh[0];
    EXPECT_EQ(spliced.root_positions[f], want.root_positions[f]) << f;
    EXPECT_TRUE(std::equal(want.frame_rotations(f), want.frame_rotations(f) + J, spliced.frame_rotations(f)))
        << f;
  }

  EXPECT_FALSE(range_request(d, 0, 39, &range, &offset, &error));  // the whole clip
  EXPECT_FALSE(range_request(d, 30, 45, &range, &offset, &error));
  EXPECT_NE(error.find("not inside the clip"), std::string::npos) << error;
  d.settings.frames = 60;  // the clip no longer fits the document
  EXPECT_FALSE(range_request(d, 10, 20, &range, &offset, &error));
  EXPECT_NE(error.find("generate the whole clip first"), std::string::npos) << error;
}

// On a long clip the request covers the range and kRangeContext frames on
// each side, re-based to its first frame, and the splice puts it back.
TEST(DocumentRequest, ARangeOfALongClipAsksOnlyForItsNeighbourhood) {
  Clip c;
  c.skeleton = test::tiny_skeleton();
  c.fps = 20.0f;
  c.num_frames = 600;
  c.rotations.assign(600 * 4, Quat(1, 0, 0, 0));
  for (int f = 0; f < 600; ++f) c.root_positions.push_back(Vec3(f * 1.0f, 90.0f, 0.0f));
  DocumentData d;
  d.settings.frames = 600;
  d.generated = std::make_shared<const Clip>(c);
  d.rig = std::make_shared<const Skeleton>(c.skeleton);
  d.keys = {keyframe_from_clip(c, 100), keyframe_from_clip(c, 310), keyframe_from_clip(c, 500)};
  PathPoint p;
  p.frame = 305, p.x = 305.0f;
  d.path = {p};
  d.settings.stand_at_end = false;
  GenerateRequest r;
  int offset = -1;
  std::string error;
  ASSERT_TRUE(range_request(d, 300, 349, &r, &offset, &error)) << error;
  EXPECT_EQ(offset, 260);
  EXPECT_EQ(r.frames, 130);                       // 260..389
  ASSERT_EQ(r.keyframes.size(), 40u + 40u + 1u);  // the kept context and the key at 310
  EXPECT_EQ(r.keyframes.front().frame, 0);
  EXPECT_EQ(r.keyframes.front().root_position, c.root_positions[260]);
  EXPECT_EQ(r.keyframes[40].frame, 50);  // the document's key at 310
  EXPECT_EQ(r.keyframes.back().frame, 129);
  ASSERT_EQ(r.path.size(), 1u);
  EXPECT_EQ(r.path[0].frame, 45);
  Clip fresh = c;
  fresh.num_frames = r.frames;
  fresh.rotations.assign(static_cast<size_t>(r.frames) * 4, Quat(0, 1, 0, 0));
  fresh.root_positions.assign(r.frames, Vec3(-1.0f));
  for (int f = 0; f < r.frames; ++f) fresh.root_positions[f].x = -1.0f - f;
  const Clip spliced = splice_range(c, fresh, 300, 349, offset);
  ASSERT_EQ(spliced.num_frames, 600);
  for (int f = 0; f < 600; ++f) {
    const bool in = f >= 300 && f <= 349;
    EXPECT_EQ(spliced.root_positions[f].x, in ? -1.0f - (f - 260) : f * 1.0f) << f;
  }
  const std::vector<float> old_p(600 * 2, 0.25f), fresh_p(130 * 2, 0.75f);
  const std::vector<float> mixed = splice_range(old_p, fresh_p, 600, 300, 349, offset);
  ASSERT_EQ(mixed.size(), old_p.size());
  EXPECT_EQ(mixed[299 * 2], 0.25f);
  EXPECT_EQ(mixed[300 * 2], 0.75f);
  EXPECT_EQ(mixed[349 * 2 + 1], 0.75f);
  EXPECT_EQ(mixed[350 * 2], 0.25f);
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
  // The path's one point, then (stand at end) its x and z on every later frame.
  ASSERT_EQ(r.path.size(), 80u - 5u);
  EXPECT_EQ(r.path[0], p);
  for (const PathPoint& q : r.path) {
    EXPECT_EQ(q.frame, &q - &r.path[0] + 5);
    EXPECT_EQ(q.x, 3.0f);
    EXPECT_FALSE(q.has_heading);
  }
  d.settings.stand_at_end = false;
  ASSERT_EQ(request_from_document(d).path.size(), 1u);
}

}  // namespace
}  // namespace mofa

// MotionGenerator on a tiny random-weight model written by the test:
// request validation, determinism, exact keyframes, no pop around them,
// cancellation, concurrent use, and clear errors for bad model files.
// A random network says nothing about motion quality; what is tested here is
// the plumbing around it (conditions, imputation, decoding, threading).
#include "model/generate.h"

#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <thread>

#include "clip/representation.h"
#include "io/model_file.h"
#include "model/stand.h"
#include "model/trained_model.h"
#include "skeleton/skeleton_json.h"
#include "tiny_model.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;
using test::tiny_config;
using test::tiny_model;
using test::tiny_skeleton;

Quat random_rotation(std::mt19937& rng, float max_angle) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Vec3 axis(u(rng), u(rng), u(rng));
  if (glm::length(axis) < 0.1f) axis = Vec3(0, 1, 0);
  return quat_from_axis_angle(glm::normalize(axis), max_angle * u(rng));
}

Keyframe random_keyframe(int frame, unsigned seed, Vec3 root) {
  std::mt19937 rng(seed);
  Keyframe k;
  k.frame = frame;
  for (int j = 0; j < 4; ++j) k.local_rotations.push_back(random_rotation(rng, 1.0f));
  k.root_position = root;
  return k;
}

GenerateRequest test_request(int frames = 40, int steps = 8) {
  GenerateRequest r;
  r.frames = frames;
  r.steps = steps;
  r.seed = 42;
  r.keyframes = {random_keyframe(0, 1, Vec3(0, 90, 0)), random_keyframe(20, 2, Vec3(150, 88, 260)),
                 random_keyframe(frames - 1, 3, Vec3(-40, 92, 400))};
  for (int f = 0; f < frames; f += 4) r.path.push_back({f, f * 1.0f, f * 10.0f});
  return r;
}

bool same_clip(const Clip& a, const Clip& b) {
  if (a.num_frames != b.num_frames || a.rotations.size() != b.rotations.size()) return false;
  for (size_t i = 0; i < a.rotations.size(); ++i) {
    if (std::memcmp(&a.rotations[i], &b.rotations[i], sizeof(Quat)) != 0) return false;
  }
  for (size_t i = 0; i < a.root_positions.size(); ++i) {
    if (std::memcmp(&a.root_positions[i], &b.root_positions[i], sizeof(Vec3)) != 0) return false;
  }
  return true;
}

class GenerateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    torch::set_num_threads(1);
    path_ = new std::string(
        (fs::temp_directory_path() / ("mofa_generate_" + std::to_string(::getpid()) + ".mofa")).string());
    std::string error;
    ASSERT_TRUE(save_trained_model(*path_, tiny_model(), &error)) << error;
    gen_ = MotionGenerator::load(*path_, &error).release();
    ASSERT_NE(gen_, nullptr) << error;
  }
  static void TearDownTestSuite() {
    delete gen_;
    fs::remove(*path_);
    delete path_;
  }
  void SetUp() override { torch::set_num_threads(1); }
  static std::vector<Clip> run(const GenerateRequest& r) {
    std::vector<Clip> clips;
    std::string error;
    EXPECT_TRUE(gen_->generate(r, nullptr, &clips, &error)) << error;
    return clips;
  }

  static std::string* path_;
  static MotionGenerator* gen_;
};
std::string* GenerateTest::path_ = nullptr;
MotionGenerator* GenerateTest::gen_ = nullptr;

TEST_F(GenerateTest, LoadsTheModelItsSkeletonAndLimits) {
  EXPECT_EQ(gen_->window_frames(), 48);
  EXPECT_EQ(gen_->skeleton().names, tiny_skeleton().names);
  EXPECT_EQ(gen_->config().d_model, 16);
  const std::vector<Clip> clips = run(test_request());
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips[0].num_frames, 40);
  EXPECT_EQ(clips[0].fps, 20.0f);
  EXPECT_EQ(clips[0].skeleton.names, tiny_skeleton().names);
  EXPECT_TRUE(clips[0].valid());
}

TEST_F(GenerateTest, InvalidRequestsAreErrorsNotCrashes) {
  struct Case {
    std::function<void(GenerateRequest&)> edit;
    const char* expect;
  };
  const Case cases[] = {
      {[](GenerateRequest& r) { r.frames = 2401; }, "frames: 2401 out of range [1, 2400]"},
      {[](GenerateRequest& r) { r.keyframes[1].frame = 40; }, "keyframes[1].frame: 40 out of range [0, 40)"},
      {[](GenerateRequest& r) { r.keyframes[1].local_rotations.resize(21); },
       "keyframes[1].local_rotations: 21 rotations"},
      {[](GenerateRequest& r) { r.steps = 0; }, "steps: 0"},
      {[](GenerateRequest& r) { r.candidates = 17; }, "candidates: 17"},
      {[](GenerateRequest& r) { r.sampler = "heun"; }, "sampler: unknown name 'heun'"},
      {[](GenerateRequest& r) { r.path_guidance = 6.0f; }, "path_guidance: 6.000000 out of range [0, 5"},
  };
  for (const Case& c : cases) {
    GenerateRequest r = test_request();
    c.edit(r);
    std::vector<Clip> clips(2);
    std::string error;
    EXPECT_FALSE(gen_->generate(r, nullptr, &clips, &error));
    EXPECT_NE(error.find(c.expect), std::string::npos) << error;
    EXPECT_EQ(clips.size(), 2u);
  }
}

TEST_F(GenerateTest, SameSeedSameClipsOtherSeedDiffers) {
  GenerateRequest r = test_request();
  r.candidates = 3;
  const std::vector<Clip> a = run(r), b = run(r);
  ASSERT_EQ(a.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_clip(a[i], b[i])) << i;
  // Candidates differ from each other (their noise does) away from keyframes.
  EXPECT_FALSE(same_clip(a[0], a[1]));
  EXPECT_FALSE(same_clip(a[1], a[2]));
  r.seed = 43;
  const std::vector<Clip> c = run(r);
  EXPECT_FALSE(same_clip(a[0], c[0]));
  // The global RNG is not used: drawing from it changes nothing.
  torch::randn({100});
  r.seed = 42;
  EXPECT_TRUE(same_clip(run(r)[2], a[2]));
}

// Guidance 0 is the prediction without the path (u + 0 (c - u)): the same
// clip as a request without one, up to the rounding of twice the rows; and
// guidance 2 moves it further from there than guidance 1 does.
TEST_F(GenerateTest, PathGuidanceZeroIgnoresThePathTwoPushesPastOne) {
  GenerateRequest r = test_request();
  r.exact_path = false;
  r.exact_keyframes = false;  // else the path's x, z on key frames are kept
  for (Keyframe& k : r.keyframes) k.has_root = false;
  GenerateRequest pathless = r;
  pathless.path.clear();
  auto distance = [](const Clip& a, const Clip& b) {
    double d = 0.0;
    for (size_t i = 0; i < a.root_positions.size(); ++i)
      d += glm::length(a.root_positions[i] - b.root_positions[i]);
    for (size_t i = 0; i < a.rotations.size(); ++i)
      d += 1.0 - std::fabs(glm::dot(a.rotations[i], b.rotations[i]));
    return d;
  };
  const Clip none = run(pathless)[0];
  r.path_guidance = 0.0f;
  EXPECT_LT(distance(run(r)[0], none), 1e-2);
  r.path_guidance = 1.0f;
  const Clip one = run(r)[0];
  r.path_guidance = 2.0f;
  const Clip two = run(r)[0];
  EXPECT_GT(distance(one, none), 1.0);
  EXPECT_GT(distance(two, none), distance(one, none));
}

TEST_F(GenerateTest, ExactKeyframesArePosedAndPlacedInTheRequestFrame) {
  for (const char* sampler : {"dpmpp", "ddim", "ddpm"}) {
    GenerateRequest r = test_request();
    r.sampler = sampler;
    r.candidates = 2;
    const std::vector<Clip> clips = run(r);
    ASSERT_EQ(clips.size(), 2u);
    for (const Clip& clip : clips) {
      for (const Keyframe& k : r.keyframes) {
        for (int j = 0; j < 4; ++j) {
          EXPECT_TRUE(same_rotation(clip.frame_rotations(k.frame)[j], k.local_rotations[j], 1e-4f))
              << sampler << " frame " << k.frame << " joint " << j << ": "
              << rotation_distance(clip.frame_rotations(k.frame)[j], k.local_rotations[j]);
        }
        // Not canonicalised: the root is where the request put it.
        EXPECT_NEAR(clip.root_positions[k.frame].x, k.root_position.x, 1e-3f) << sampler;
        EXPECT_NEAR(clip.root_positions[k.frame].y, k.root_position.y, 1e-3f) << sampler;
        EXPECT_NEAR(clip.root_positions[k.frame].z, k.root_position.z, 1e-3f) << sampler;
      }
    }
  }
  // Without the option the keyframes are only conditions: a random network
  // does not reproduce them.
  GenerateRequest loose = test_request();
  loose.exact_keyframes = false;
  const Clip clip = run(loose)[0];
  const Keyframe& k = loose.keyframes[1];
  EXPECT_GT(rotation_distance(clip.frame_rotations(k.frame)[3], k.local_rotations[3]), 1e-3f);
}

TEST_F(GenerateTest, WithoutARootOnlyThePoseBelowTheHeadingIsKept) {
  GenerateRequest r = test_request();
  for (Keyframe& k : r.keyframes) k.has_root = false;
  r.path.clear();
  const Clip clip = run(r)[0];
  for (const Keyframe& k : r.keyframes) {
    for (int j = 1; j < 4; ++j)
      EXPECT_TRUE(same_rotation(clip.frame_rotations(k.frame)[j], k.local_rotations[j], 1e-4f));
    // The root matches up to a turn about the vertical: the heading was free.
    const Quat turn = clip.frame_rotations(k.frame)[0] * glm::inverse(k.local_rotations[0]);
    EXPECT_LT(glm::length(turn * Vec3(0, 1, 0) - Vec3(0, 1, 0)), 1e-3f);
  }
}

// Mean joint rotation change (radians) from frame f to f + 1.
float pose_change(const Clip& c, int f) {
  float sum = 0.0f;
  for (int j = 0; j < c.num_joints(); ++j)
    sum += rotation_distance(c.frame_rotations(f)[j], c.frame_rotations(f + 1)[j]);
  return sum / c.num_joints();
}

// A weak check, and only that: a random network has not learnt to lead
// into a keyframe, so nothing here can show smoothness (the evaluation
// measures that on a trained model; diffusion_test's
// ImputationPullsNeighboursOfAnUnconditionalModel shows the pull on a toy).
// Measured with this model, imputed and pasted-after-sampling keyframes
// give the same steps, and poses far from what the network produces (random
// rotations) jump by about 2 rad whichever way. What it does check: with
// keyframe poses the network itself produces (another sample's frames, at
// the same frames), the steps into and out of the exact keyframes are
// within a small factor of the typical step elsewhere (1.1x to 2.1x across
// model seeds), so the exact-keyframes path (normalising, imputing,
// denormalising, decoding the heading) adds no jump of its own.
TEST_F(GenerateTest, NoPopAroundExactKeyframes) {
  GenerateRequest r = test_request(48, 10);
  r.keyframes.clear();
  r.path.clear();
  r.candidates = 4;
  GenerateRequest source = r;
  source.seed = 99;
  const std::vector<Clip> poses = run(source);
  for (int f : {12, 30}) {
    Keyframe k;
    k.frame = f;
    k.local_rotations.assign(poses[0].frame_rotations(f), poses[0].frame_rotations(f) + 4);
    k.root_position = poses[0].root_positions[f];
    r.keyframes.push_back(k);
  }
  std::vector<float> around, elsewhere;
  for (const Clip& c : run(r)) {
    for (int f = 0; f + 1 < c.num_frames; ++f) {
      const bool near_key = f == 11 || f == 12 || f == 29 || f == 30;
      (near_key ? around : elsewhere).push_back(pose_change(c, f));
    }
  }
  std::sort(elsewhere.begin(), elsewhere.end());
  const float typical = elsewhere[elsewhere.size() / 2];
  float mean = 0.0f;
  for (float a : around) mean += a / around.size();
  EXPECT_LT(mean, 3.0f * typical) << "mean step at keyframes " << mean << ", median elsewhere " << typical;
}

// Blending into imputed values: keys stay exact, the steps into and out of
// a key shrink (a random network does not lead into random poses, so the
// pop is large without it), and frames beyond the blend radius of every key
// are bitwise those of the unblended clip.
TEST_F(GenerateTest, BlendEasesIntoKeysAndLeavesFarFramesAlone) {
  GenerateRequest r = test_request(48, 10);  // keys at 0, 20, 47 with roots
  r.path.clear();
  r.blend_seconds = 0.0f;
  const Clip plain = run(r)[0];
  r.blend_seconds = 0.3f;  // 6 frames at 20 fps
  const Clip blended = run(r)[0];
  for (const Keyframe& k : r.keyframes) {
    for (int j = 0; j < 4; ++j)
      EXPECT_LT(rotation_distance(blended.frame_rotations(k.frame)[j], k.local_rotations[j]), 1e-3f)
          << k.frame;
    EXPECT_LT(glm::length(blended.root_positions[k.frame] - k.root_position), 1e-2f) << k.frame;
  }
  float step_plain = 0.0f, step_blended = 0.0f;
  for (int f : {0, 19, 20, 46}) {
    step_plain += pose_change(plain, f);
    step_blended += pose_change(blended, f);
  }
  EXPECT_LT(step_blended, 0.7f * step_plain);
  for (int f = 0; f < 48; ++f) {
    const bool far = f >= 7 && f <= 13 ? true : f >= 27 && f <= 40;
    if (!far) continue;
    EXPECT_EQ(std::memcmp(plain.frame_rotations(f), blended.frame_rotations(f), 4 * sizeof(Quat)), 0) << f;
    EXPECT_EQ(std::memcmp(&plain.root_positions[f], &blended.root_positions[f], sizeof(Vec3)), 0) << f;
  }
}

// A walk that stops: from kSettleFrames after the stop the pelvis and legs
// hold one pose on the path's last point (both feet still), the spine is
// still the model's; and the same path walking on is not held.
TEST_F(GenerateTest, WhereThePathStopsTheLowerBodyStandsAndTheSpineDoesNot) {
  GenerateRequest r;
  r.frames = 48;
  r.steps = 8;
  r.seed = 42;
  for (int f = 0; f < r.frames; ++f) r.path.push_back({f, 0.0f, 5.0f * std::min(f, 19)});
  const Clip c = run(r)[0];
  const int first = 19 + kSettleFrames, spine = 3;
  float spine_moves = 0.0f;
  for (int f = first + 1; f < r.frames; ++f) {
    EXPECT_LT(glm::length(c.root_positions[f] - c.root_positions[first]), 1e-3f) << f;
    for (int j = 0; j < 3; ++j)  // Hips, LeftUpLeg, RightUpLeg
      EXPECT_LT(rotation_distance(c.frame_rotations(f)[j], c.frame_rotations(first)[j]), 1e-4f) << f << " " << j;
    spine_moves = std::max(spine_moves, rotation_distance(c.frame_rotations(f)[spine], c.frame_rotations(first)[spine]));
  }
  EXPECT_LT(std::hypot(c.root_positions[first].x, c.root_positions[first].z - 95.0f), 1e-2f);  // the last point
  EXPECT_GT(spine_moves, 1e-2f);

  // Both feet are down where it stands, whatever the contact head says.
  TrainedModel m = tiny_model();
  m.config.contact_joints = 2;
  torch::manual_seed(5);
  m.model = MofaModel(m.config);
  std::string error;
  const auto with_head = MotionGenerator::create(std::move(m), &error);
  ASSERT_NE(with_head, nullptr) << error;
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  ASSERT_TRUE(with_head->generate(r, nullptr, &clips, &error, &contacts)) << error;
  ASSERT_EQ(contacts[0].size(), static_cast<size_t>(r.frames) * 2);
  for (int f = 0; f < r.frames; ++f)
    for (int k = 0; k < 2; ++k) {
      const float p = contacts[0][f * 2 + k];
      if (f >= first) EXPECT_EQ(p, 1.0f) << f;
      else EXPECT_LT(p, 1.0f) << f;
    }

  for (int f = 20; f < r.frames; ++f) r.path[f].z = 5.0f * f;  // walking on
  const Clip on = run(r)[0];
  EXPECT_GT(glm::length(on.root_positions[r.frames - 1] - on.root_positions[first]), 50.0f);
}

TEST_F(GenerateTest, ContactProbabilitiesComeWithAContactHeadOnly) {
  GenerateRequest r = test_request();
  r.candidates = 2;
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  ASSERT_TRUE(gen_->generate(r, nullptr, &clips, &error, &contacts)) << error;
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_TRUE(contacts[0].empty());  // the tiny model has no contact head

  TrainedModel m = tiny_model();
  m.config.contact_joints = 2;
  torch::manual_seed(5);
  m.model = MofaModel(m.config);
  const auto with_head = MotionGenerator::create(std::move(m), &error);
  ASSERT_NE(with_head, nullptr) << error;
  ASSERT_TRUE(with_head->generate(r, nullptr, &clips, &error, &contacts)) << error;
  ASSERT_EQ(contacts.size(), 2u);
  for (const auto& c : contacts) {
    ASSERT_EQ(c.size(), static_cast<size_t>(r.frames) * 2);
    for (float p : c) EXPECT_TRUE(p > 0.0f && p < 1.0f) << p;
  }
  EXPECT_NE(contacts[0], contacts[1]);  // each candidate's own
}

TEST_F(GenerateTest, CancelsBetweenSteps) {
  GenerateRequest r = test_request(40, 10);
  int calls = 0, last_total = 0;
  std::vector<Clip> clips(1);
  std::string error;
  EXPECT_FALSE(gen_->generate(
      r,
      [&](int step, int steps) {
        ++calls;
        last_total = steps;
        EXPECT_EQ(step, calls);
        return step < 3;
      },
      &clips, &error));
  EXPECT_EQ(error, "cancelled");
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(last_total, 10);
  EXPECT_EQ(clips[0].num_frames, 0);  // untouched
  // Progress that never cancels sees every step and changes nothing.
  calls = 0;
  std::vector<Clip> with_progress;
  ASSERT_TRUE(gen_->generate(
      r, [&](int, int) { return ++calls > 0; }, &with_progress, &error))
      << error;
  EXPECT_EQ(calls, 10);
  EXPECT_TRUE(same_clip(with_progress[0], run(r)[0]));
}

TEST_F(GenerateTest, ConcurrentGenerateMatchesSerial) {
  GenerateRequest a = test_request(40, 8), b = test_request(32, 6);
  b.seed = 9;
  b.sampler = "ddpm";
  b.candidates = 2;
  const std::vector<Clip> serial_a = run(a), serial_b = run(b);
  std::vector<Clip> par_a, par_b;
  std::string err_a, err_b;
  std::atomic<bool> done{false};
  // A "render" thread reading the generator while two threads sample.
  std::thread render([&] {
    while (!done) {
      volatile int n = gen_->skeleton().num_joints() + gen_->max_frames();
      (void)n;
    }
  });
  std::thread ta([&] { gen_->generate(a, nullptr, &par_a, &err_a); });
  std::thread tb([&] { gen_->generate(b, nullptr, &par_b, &err_b); });
  ta.join();
  tb.join();
  done = true;
  render.join();
  ASSERT_EQ(par_a.size(), 1u) << err_a;
  ASSERT_EQ(par_b.size(), 2u) << err_b;
  EXPECT_TRUE(same_clip(par_a[0], serial_a[0]));
  EXPECT_TRUE(same_clip(par_b[0], serial_b[0]));
  EXPECT_TRUE(same_clip(par_b[1], serial_b[1]));
}

// Bad model files ----------------------------------------------------------

class GenerateModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    path_ =
        (fs::temp_directory_path() / ("mofa_generate_bad_" + std::to_string(::getpid()) + ".mofa")).string();
  }
  void TearDown() override { fs::remove(path_); }

  // Loads and expects failure with `expect` in the message and the path.
  void expect_error(const std::string& expect) {
    std::string error;
    EXPECT_EQ(MotionGenerator::load(path_, &error), nullptr);
    EXPECT_NE(error.find(path_), std::string::npos) << error;
    EXPECT_NE(error.find(expect), std::string::npos) << "got: " << error << "\nwanted: " << expect;
  }
  // The tiny model's file with its parsed parts edited.
  void write_edited(const std::function<void(ModelFile&)>& edit) {
    std::string error;
    ASSERT_TRUE(save_trained_model(path_, tiny_model(), &error)) << error;
    ModelFile f;
    ASSERT_TRUE(read_model_file(path_, &f, &error)) << error;
    edit(f);
    ASSERT_TRUE(write_model_file(path_, f, false, &error)) << error;
  }
  std::string bytes() const {
    std::ifstream in(path_, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  void write_bytes(const std::string& b) const { std::ofstream(path_, std::ios::binary) << b; }

  std::string path_;
};

TEST_F(GenerateModelFileTest, MissingTruncatedCorruptAndNewerFiles) {
  expect_error("");  // missing
  std::string error;
  ASSERT_TRUE(save_trained_model(path_, tiny_model(), &error)) << error;
  const std::string good = bytes();
  ASSERT_NE(MotionGenerator::load(path_, &error), nullptr) << error;

  for (size_t cut : {size_t{0}, size_t{5}, size_t{24}, good.size() / 2, good.size() - 1}) {
    write_bytes(good.substr(0, cut));
    expect_error("");
  }
  std::string corrupt = good;
  corrupt[good.size() / 2] ^= 0x20;
  write_bytes(corrupt);
  expect_error("checksum mismatch");
  std::string newer = good;
  newer[8] = 2;
  write_bytes(newer);
  expect_error("model format version 2 is newer than this build reads (1)");
  write_bytes("not a model at all, just text that is long enough");
  expect_error("");
}

TEST_F(GenerateModelFileTest, InconsistentContentsAreClearErrors) {
  write_edited([](ModelFile& f) { f.config.erase(kSkeletonKey); });
  expect_error("no \"skeleton\"");
  write_edited([](ModelFile& f) { f.config[kSkeletonKey]["joints"][2]["parent"] = 7; });
  expect_error("skeleton.joints[2].parent");
  write_edited([](ModelFile& f) {
    Skeleton s = tiny_skeleton();
    s.names.pop_back(), s.parents.pop_back(), s.offsets.pop_back(), s.end_sites.pop_back(),
        s.has_end_site.pop_back();
    f.config[kSkeletonKey] = skeleton_to_json(s);
  });
  expect_error("the skeleton has 3 joints, the model config 4");
  write_edited([](ModelFile& f) { f.config["lmrs_block"] = 2; });
  expect_error("model config: lmrs_block: unknown field");
  write_edited([](ModelFile& f) { f.norm_mean.pop_back(), f.norm_std.pop_back(); });
  expect_error("normalisation statistics have 29 channels, the model has 30");
  write_edited([](ModelFile& f) { f.norm_std[3] = 0.0f; });
  expect_error("non-positive standard deviation");
  write_edited([](ModelFile& f) { f.config["d_model"] = 32; });
  expect_error("the model expects [32");
  write_edited([](ModelFile& f) { f.tensors.pop_back(); });
  expect_error("missing tensor");
  write_edited([](ModelFile& f) { f.config = nlohmann::json::array(); });
  expect_error("expected a JSON object");
  write_edited([](ModelFile& f) { f.config["training"] = {{"train_config", {{"diffusion_steps", 0}}}}; });
  expect_error("diffusion_steps");
}

TEST_F(GenerateModelFileTest, TrainingInfoAndScheduleLengthAreRead) {
  TrainedModel m = tiny_model();
  m.training = {{"steps", 100}, {"train_config", {{"diffusion_steps", 500}}}};
  std::string error;
  ASSERT_TRUE(save_trained_model(path_, m, &error)) << error;
  TrainedModel back;
  ASSERT_TRUE(load_trained_model(path_, &back, &error)) << error;
  EXPECT_EQ(back.diffusion_steps, 500);
  EXPECT_EQ(back.training["steps"], 100);
  EXPECT_EQ(back.skeleton.names, m.skeleton.names);
  EXPECT_EQ(back.stats.std, m.stats.std);
  EXPECT_FALSE(back.model->is_training());
}

}  // namespace
}  // namespace mofa

// Requests longer than the model's window (model/long_denoiser.h) on a tiny
// random-weight model whose window is 48 frames: keys and the path hold
// anywhere on the timeline, the same request and seed give the same bytes,
// progress counts sampler steps across the whole clip, cancel works, and a
// whole request moved and turned on the ground gives the same motion moved
// and turned (each window is seen in its own frame).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstring>
#include <random>

#include "clip/heading.h"
#include "model/generate.h"
#include "tiny_model.h"

namespace mofa {
namespace {

Keyframe key_at(int frame, unsigned seed, Vec3 root, float heading) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.4f, 0.4f);
  Keyframe k;
  k.frame = frame;
  k.local_rotations.push_back(quat_from_yaw(heading));
  for (int j = 1; j < 4; ++j) k.local_rotations.push_back(quat_from_axis_angle(Vec3(1, 0, 0), u(rng)));
  k.root_position = root;
  return k;
}

// 150 frames (four 48-frame windows): a walk along +Z at 1 m/s turning
// left, the path with headings on every frame, keys at both ends, in the
// middle and inside the last window.
GenerateRequest long_request() {
  GenerateRequest r;
  r.frames = 150;
  r.steps = 6;
  r.seed = 7;
  r.path_fit_seconds = 0.0f;  // the path imputed: these tests hold it exactly
  for (int f = 0; f < r.frames; ++f) {
    const float h = 0.01f * f;
    r.path.push_back({f, 300.0f * (1.0f - std::cos(h)), 300.0f * std::sin(h), false, 0.0f, true, h});
  }
  for (int f : {0, 75, 130, 149}) {
    const PathPoint& p = r.path[f];
    r.keyframes.push_back(key_at(f, 10 + f, Vec3(p.x, 90.0f, p.z), p.heading));
  }
  return r;
}

bool same_bytes(const Clip& a, const Clip& b) {
  return a.num_frames == b.num_frames && a.rotations.size() == b.rotations.size() &&
         std::memcmp(a.rotations.data(), b.rotations.data(), a.rotations.size() * sizeof(Quat)) == 0 &&
         std::memcmp(a.root_positions.data(), b.root_positions.data(), a.root_positions.size() * sizeof(Vec3)) == 0;
}

class LongGenerateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    std::string error;
    gen_ = MotionGenerator::create(test::tiny_model(), &error);
    ASSERT_NE(gen_, nullptr) << error;
  }
  std::vector<Clip> run(const GenerateRequest& r) {
    std::vector<Clip> clips;
    std::string error;
    EXPECT_TRUE(gen_->generate(r, nullptr, &clips, &error)) << error;
    return clips;
  }
  std::unique_ptr<MotionGenerator> gen_;
};

TEST_F(LongGenerateTest, LimitsAreTheRequestsNotTheWindows) {
  EXPECT_EQ(gen_->window_frames(), 48);
  EXPECT_EQ(gen_->max_frames(), kMaxRequestFrames);
  GenerateRequest r = long_request();
  r.frames = kMaxRequestFrames + 1;
  std::string error;
  std::vector<Clip> clips;
  EXPECT_FALSE(gen_->generate(r, nullptr, &clips, &error));
  EXPECT_NE(error.find("frames: 2401 out of range [1, 2400]"), std::string::npos) << error;
}

TEST_F(LongGenerateTest, KeysAndPathHoldAnywhereAndTheSameSeedGivesTheSameBytes) {
  GenerateRequest r = long_request();
  r.candidates = 2;
  const std::vector<Clip> a = run(r), b = run(r);
  ASSERT_EQ(a.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    ASSERT_EQ(a[c].num_frames, 150);
    ASSERT_TRUE(a[c].valid());
    EXPECT_TRUE(same_bytes(a[c], b[c])) << c;
    for (const Keyframe& k : r.keyframes) {
      for (int j = 0; j < 4; ++j)
        EXPECT_LT(rotation_distance(a[c].frame_rotations(k.frame)[j], k.local_rotations[j]), 1e-3f) << k.frame;
      EXPECT_LT(glm::length(a[c].root_positions[k.frame] - k.root_position), 1e-2f) << k.frame;
    }
    for (const PathPoint& p : r.path) {
      ASSERT_NEAR(a[c].root_positions[p.frame].x, p.x, 1e-2f) << p.frame;
      ASSERT_NEAR(a[c].root_positions[p.frame].z, p.z, 1e-2f) << p.frame;
    }
  }
  EXPECT_FALSE(same_bytes(a[0], a[1]));
  r.seed = 8;
  EXPECT_FALSE(same_bytes(run(r)[0], a[0]));
}

// Workers split a step's rows (windows x candidates) between threads; each
// row's forward is the same computation, so the clips are the same bytes.
TEST_F(LongGenerateTest, WorkersChangeNothingButTheThreads) {
  GenerateRequest r = long_request();
  r.candidates = 3;
  const std::vector<Clip> one = run(r);
  gen_->set_workers(2);
  EXPECT_EQ(gen_->workers(), 2);
  const std::vector<Clip> two = run(r);
  gen_->set_workers(5);  // more than there are rows in a short request
  r.frames = 40;
  r.keyframes.resize(1);
  r.path.resize(40);
  r.candidates = 2;
  const std::vector<Clip> short_five = run(r);
  gen_->set_workers(1);
  const std::vector<Clip> short_one = run(r);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(two.size(), 3u);
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bytes(one[c], two[c])) << c;
  for (int c = 0; c < 2; ++c) EXPECT_TRUE(same_bytes(short_five[c], short_one[c])) << c;
}

TEST_F(LongGenerateTest, ProgressCountsStepsAcrossTheClipAndCancelStopsIt) {
  GenerateRequest r = long_request();
  int calls = 0;
  std::vector<Clip> clips(1);
  std::string error;
  EXPECT_FALSE(gen_->generate(
      r,
      [&](int step, int steps) {
        EXPECT_EQ(step, ++calls);
        EXPECT_EQ(steps, r.steps);
        return step < 2;
      },
      &clips, &error));
  EXPECT_EQ(error, "cancelled");
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(clips[0].num_frames, 0);
}

// Moving and turning everything the request gives moves and turns what
// comes back by as much: where each window starts and faces comes from the
// path, not from the request's origin. Equal up to the rounding of the turn
// (measured 3e-6 rad and 1e-5 cm on average); a window fed the request's
// own coordinates would see other conditions and give other motion.
TEST_F(LongGenerateTest, AMovedAndTurnedRequestGivesTheSameMotionMovedAndTurned) {
  const GenerateRequest r = long_request();
  GenerateRequest moved = r;
  const float turn = 1.2f;
  const Quat q = quat_from_yaw(turn);
  const Vec3 shift(-350.0f, 0.0f, 520.0f);
  for (PathPoint& p : moved.path) {
    const Vec3 v = q * Vec3(p.x, 0.0f, p.z) + shift;
    p.x = v.x, p.z = v.z, p.heading = wrap_angle(p.heading + turn);
  }
  for (Keyframe& k : moved.keyframes) {
    k.root_position = q * k.root_position + shift;
    k.local_rotations[0] = q * k.local_rotations[0];
  }
  const Clip a = run(r)[0], b = run(moved)[0];
  double local = 0.0, root = 0.0;
  int n = 0;
  for (int f = 0; f < r.frames; ++f) {
    for (int j = 1; j < 4; ++j) local += rotation_distance(a.frame_rotations(f)[j], b.frame_rotations(f)[j]);
    root += glm::length(q * a.root_positions[f] + shift - b.root_positions[f]);
    n += 3;
  }
  EXPECT_LT(local / n, 1e-3) << "mean local rotation difference";
  EXPECT_LT(root / r.frames, 0.05) << "mean root difference, cm";
}

}  // namespace
}  // namespace mofa

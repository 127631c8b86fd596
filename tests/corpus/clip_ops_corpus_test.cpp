// Resampling, canonicalisation, mirroring, the representation, foot contacts
// and degrade on real Bandai-Namco clips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "clip/clip_ops.h"
#include "clip/contacts.h"
#include "clip/heading.h"
#include "clip/mirror.h"
#include "clip/representation.h"
#include "clip_corpus.h"
#include "data/degrade.h"
#include "skeleton/symmetry.h"

using namespace mofa;

namespace {

constexpr float kDeg = 3.14159265f / 180.0f;

const char* const kClips[] = {
    "dataset-2_walk_normal_001",        "dataset-2_raise-up-both-hands_normal_001",
    "dataset-2_run_active_001",         "dataset-2_walk-turn-left_normal_001",
    "dataset-1_walk_normal_001",        "dataset-1_walk-back_normal_001",  // joint_Root kept: 22 joints
    "dataset-1_dance-short_normal_001",
};

double max_distance(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i]));
  return worst;
}

}  // namespace

TEST(CorpusClipOps, BandaiRigMirrorsWithBehaviourLimbs) {
  MOFA_REQUIRE_CORPUS_CLIP("dataset-2_walk_normal_001", c);
  ASSERT_EQ(c.num_joints(), 21);
  ASSERT_EQ(c.skeleton.names[0], "Hips");
  MirrorMap map;
  std::string error;
  ASSERT_TRUE(build_mirror_map(c.skeleton, &map, &error)) << error;
  const Mat3& hips = map.reflection[0];
  EXPECT_EQ(hips[1][1], -1.0f);  // Hips' left is local Y
  EXPECT_EQ(map.reflection[c.skeleton.find("Chest")][2][2], -1.0f);
  EXPECT_EQ(map.reflection[c.skeleton.find("UpperArm_L")][0][0] +
                map.reflection[c.skeleton.find("UpperArm_L")][1][1] +
                map.reflection[c.skeleton.find("UpperArm_L")][2][2],
            -3.0f);
}

TEST(CorpusClipOps, MirrorIsAnXReflectionAndItsOwnInverse) {
  for (const char* name : kClips) {
    MOFA_REQUIRE_CORPUS_CLIP(name, c);
    Symmetry sym;
    ASSERT_TRUE(find_symmetry(c.skeleton, &sym, nullptr));
    Clip m = c;
    std::string error;
    ASSERT_TRUE(mirror(&m, &error)) << name << ": " << error;
    const auto a = test::joint_positions_double(c), b = test::joint_positions_double(m);
    const int joints = c.num_joints();
    double worst = 0.0;
    for (int f = 0; f < c.num_frames; ++f) {
      for (int j = 0; j < joints; ++j) {
        glm::dvec3 p = a[static_cast<size_t>(f) * joints + sym.partner[j]];
        p.x = -p.x;
        worst = std::max(worst, glm::length(b[static_cast<size_t>(f) * joints + j] - p));
      }
    }
    EXPECT_LT(worst, 0.1) << name << ": the rig's own left/right asymmetry is 0.04 cm";
    ASSERT_TRUE(mirror(&m, &error));
    EXPECT_LT(max_distance(a, test::joint_positions_double(m)), 1e-3) << name;
  }
}

TEST(CorpusClipOps, MirroredRotationsLookLikeRealOnes) {
  // Raising both hands is nearly symmetric: the mirror of each joint's local
  // rotation should be close to the real one. A wrong reflection choice
  // (an extra half turn somewhere in a chain) would put joints ~180 deg off.
  MOFA_REQUIRE_CORPUS_CLIP("dataset-2_raise-up-both-hands_normal_001", c);
  Clip m = c;
  ASSERT_TRUE(mirror(&m, nullptr));
  for (int j = 0; j < c.num_joints(); ++j) {
    double sum = 0.0;
    for (int f = 0; f < c.num_frames; ++f)
      sum += rotation_distance(m.frame_rotations(f)[j], c.frame_rotations(f)[j]);
    EXPECT_LT(sum / c.num_frames, 25.0 * kDeg) << c.skeleton.names[j];
  }
}

TEST(CorpusClipOps, HeadingPointsWhereTheWalkGoes) {
  struct Case {
    const char* name;
    float travel_minus_heading_deg;
  };
  for (const Case& k : {Case{"dataset-2_walk_normal_001", 0.0f}, Case{"dataset-1_walk_normal_001", 0.0f},
                        Case{"dataset-1_walk-back_normal_001", 180.0f}}) {
    MOFA_REQUIRE_CORPUS_CLIP(k.name, c);
    const std::vector<float> h = clip_headings(c);
    double sin_sum = 0.0, cos_sum = 0.0;
    int n = 0;
    for (int f = 7; f + 7 < c.num_frames; ++f) {
      const Vec3 v = c.root_positions[f + 7] - c.root_positions[f - 7];
      if (std::hypot(v.x, v.z) < 14.0f) continue;  // under 30 cm/s: no direction of travel
      const float d = wrap_angle(std::atan2(v.x, v.z) - h[f]);
      sin_sum += std::sin(d), cos_sum += std::cos(d), ++n;
    }
    ASSERT_GT(n, 10) << k.name;
    const float mean = static_cast<float>(std::atan2(sin_sum, cos_sum));
    EXPECT_LT(std::abs(wrap_angle(mean - k.travel_minus_heading_deg * kDeg)), 15.0f * kDeg) << k.name;
  }
}

TEST(CorpusClipOps, CanonicalizeAndResample) {
  for (const char* name : kClips) {
    MOFA_REQUIRE_CORPUS_CLIP(name, c);
    canonicalize(&c);
    EXPECT_NEAR(clip_headings(c)[0], 0.0f, 1e-4f) << name;
    EXPECT_EQ(c.root_positions[0].x, 0.0f);
    EXPECT_EQ(c.root_positions[0].z, 0.0f);
    const std::vector<Vec3> p = clip_joint_positions(c);
    float lowest = 1e9f;
    for (int j = 0; j < c.num_joints(); ++j) lowest = std::min(lowest, p[j].y);
    EXPECT_NEAR(lowest, 0.0f, 1e-3f) << name;

    const Clip r = resample(c, 20.0f);  // at the file's 30.00003 fps
    EXPECT_EQ(r.num_frames, (c.num_frames - 1) * 2 / 3 + 1) << name;
    EXPECT_TRUE(r.valid());
    // At exactly 30 fps every second 20 fps frame is a source frame.
    Clip exact = c;
    exact.fps = 30.0f;
    const std::vector<Vec3> q = clip_joint_positions(resample(exact, 20.0f));
    const int joints = c.num_joints();
    for (int i = 0; 2 * i < r.num_frames; ++i) {
      for (int j = 0; j < joints; ++j) {
        ASSERT_EQ(q[2 * i * joints + j], p[3 * i * joints + j]) << name;
      }
    }
  }
}

TEST(CorpusClipOps, RepresentationRoundTripsBelowAMicron) {
  for (const char* name : kClips) {
    MOFA_REQUIRE_CORPUS_CLIP(name, raw);
    Clip canonical = raw;
    canonicalize(&canonical);
    for (const Clip* c : {&raw, &canonical}) {
      const std::vector<float> x = motion_features(*c);
      ASSERT_EQ(x.size(), static_cast<size_t>(c->num_frames) * motion_feature_size(c->num_joints()));
      Clip back;
      ASSERT_TRUE(clip_from_features(c->skeleton, c->fps, x.data(), c->num_frames, &back)) << name;
      EXPECT_LT(max_distance(test::joint_positions_double(*c), test::joint_positions_double(back)), 1e-4)
          << name;
    }
  }
}

TEST(CorpusClipOps, LocalMotionIgnoresWhereTheClipIs) {
  MOFA_REQUIRE_CORPUS_CLIP("dataset-2_walk-turn-left_normal_001", c);
  Clip canonical = c;
  canonicalize(&canonical);
  const std::vector<float> a = motion_features(c), b = motion_features(canonical);
  const int width = motion_feature_size(c.num_joints());
  float worst = 0.0f;
  for (int f = 0; f < c.num_frames; ++f) {
    for (int k = 0; k < local_feature_size(c.num_joints()); ++k) {
      worst = std::max(worst, std::abs(a[f * width + k] - b[f * width + k]));
    }
  }
  EXPECT_LT(worst, 1e-5f);
}

TEST(CorpusClipOps, WalkHasAlternatingFootContacts) {
  MOFA_REQUIRE_CORPUS_CLIP("dataset-2_walk_normal_001", c);
  FootContacts fc;
  std::string error;
  ASSERT_TRUE(foot_contacts(c, ContactParams{}, &fc, &error)) << error;
  EXPECT_EQ(fc.left_joints.size(), 2u);  // Foot_L, Toes_L
  int left = 0, right = 0, neither = 0, left_steps = 0, right_steps = 0;
  for (int f = 0; f < fc.num_frames; ++f) {
    left += fc.left[f], right += fc.right[f], neither += !(fc.left[f] || fc.right[f]);
    if (f > 0 && fc.left[f] && !fc.left[f - 1]) ++left_steps;
    if (f > 0 && fc.right[f] && !fc.right[f - 1]) ++right_steps;
  }
  const float n = static_cast<float>(fc.num_frames);
  // Walking: each foot down a bit over half the time, never both up.
  EXPECT_GT(left / n, 0.4f);
  EXPECT_LT(left / n, 0.75f);
  EXPECT_GT(right / n, 0.4f);
  EXPECT_LT(right / n, 0.75f);
  EXPECT_LT(neither / n, 0.05f);
  // 273 frames (9 s) of walking: several steps per foot.
  EXPECT_GE(left_steps, 5);
  EXPECT_GE(right_steps, 5);
  EXPECT_LE(std::abs(left_steps - right_steps), 1);
}

TEST(CorpusClipOps, RunHasFlightPhases) {
  MOFA_REQUIRE_CORPUS_CLIP("dataset-2_run_active_001", c);
  FootContacts fc;
  ASSERT_TRUE(foot_contacts(c, ContactParams{}, &fc, nullptr));
  int neither = 0;
  for (int f = 0; f < fc.num_frames; ++f) neither += !(fc.left[f] || fc.right[f]);
  EXPECT_GT(neither, fc.num_frames / 10);
}

TEST(CorpusClipOps, DegradeMovesOnlyTheRoot) {
  MOFA_REQUIRE_CORPUS_CLIP("dataset-2_walk_normal_001", c);
  canonicalize(&c);
  DegradeParams p;
  p.seed = 7;
  const Clip d = degrade(c, p);
  const std::vector<float> a = motion_features(c), b = motion_features(d);
  const int width = motion_feature_size(c.num_joints());
  double moved = 0.0;
  for (int f = 0; f < c.num_frames; ++f) {
    for (int j = 1; j < c.num_joints(); ++j) ASSERT_EQ(d.frame_rotations(f)[j], c.frame_rotations(f)[j]);
    for (int k = 0; k < local_feature_size(c.num_joints()); ++k)
      ASSERT_NEAR(a[f * width + k], b[f * width + k], 1e-5f);
    moved += glm::length(d.root_positions[f] - c.root_positions[f]);
  }
  EXPECT_GT(moved / c.num_frames, 3.0);
  const Clip again = degrade(c, p);
  EXPECT_EQ(again.root_positions, d.root_positions);
}

TEST(CorpusClipOps, EveryClipMirrorsAndRoundTrips) {
  namespace fs = std::filesystem;
  const std::string root = default_corpus_root();
  if (!fs::is_directory(root))
    GTEST_SKIP() << "corpus not found at " << root << " (set MOFA_DATA_ROOT); skipping";
  int clips = 0;
  double worst_round_trip = 0.0, worst_mirror_twice = 0.0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".bvh") continue;
    Clip c;
    std::string error;
    ASSERT_TRUE(load_bvh_clip(entry.path().string(), &c, &error)) << error;
    canonicalize(&c);
    const auto p = test::joint_positions_double(c);
    const std::vector<float> x = motion_features(c);
    Clip back;
    ASSERT_TRUE(clip_from_features(c.skeleton, c.fps, x.data(), c.num_frames, &back)) << entry.path();
    worst_round_trip = std::max(worst_round_trip, max_distance(p, test::joint_positions_double(back)));
    Clip m = c;
    ASSERT_TRUE(mirror(&m, &error) && mirror(&m, &error)) << entry.path() << ": " << error;
    worst_mirror_twice = std::max(worst_mirror_twice, max_distance(p, test::joint_positions_double(m)));
    ++clips;
  }
  EXPECT_GT(clips, 2900);
  EXPECT_LT(worst_round_trip, 1e-4);
  EXPECT_LT(worst_mirror_twice, 1e-4);
  RecordProperty("worst_round_trip_cm", std::to_string(worst_round_trip));
}

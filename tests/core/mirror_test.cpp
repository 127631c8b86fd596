#include "clip/mirror.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clip/clip_ops.h"
#include "clip/heading.h"
#include "clip_fixtures.h"
#include "skeleton/symmetry.h"

using namespace mofa;

namespace {

// Mirrored positions are the original's, x flipped, left and right swapped.
void expect_mirror_image(const Clip& original, const Clip& mirrored, float tolerance) {
  Symmetry sym;
  ASSERT_TRUE(find_symmetry(original.skeleton, &sym, nullptr));
  const std::vector<Vec3> a = clip_joint_positions(original), b = clip_joint_positions(mirrored);
  const int joints = original.num_joints();
  float worst = 0.0f;
  for (int f = 0; f < original.num_frames; ++f) {
    for (int j = 0; j < joints; ++j) {
      const Vec3 p = a[static_cast<size_t>(f) * joints + sym.partner[j]];
      worst = std::max(worst, glm::length(b[static_cast<size_t>(f) * joints + j] - Vec3(-p.x, p.y, p.z)));
    }
  }
  EXPECT_LT(worst, tolerance);
}

void expect_same_clip(const Clip& a, const Clip& b) {
  ASSERT_EQ(a.num_frames, b.num_frames);
  for (int f = 0; f < a.num_frames; ++f) {
    EXPECT_NEAR(glm::length(a.root_positions[f] - b.root_positions[f]), 0.0f, 1e-4f);
    for (int j = 0; j < a.num_joints(); ++j) {
      EXPECT_TRUE(same_rotation(a.frame_rotations(f)[j], b.frame_rotations(f)[j], 2e-5f)) << f << " " << j;
    }
  }
}

bool is_diagonal(const Mat3& m, float x, float y, float z) {
  Mat3 d(1.0f);
  d[0][0] = x, d[1][1] = y, d[2][2] = z;
  for (int c = 0; c < 3; ++c) {
    if (glm::length(m[c] - d[c]) > 1e-6f) return false;
  }
  return true;
}

}  // namespace

TEST(Mirror, WorldAlignedRigFlipsX) {
  const Skeleton sk = test::world_aligned_skeleton();
  MirrorMap map;
  std::string error;
  ASSERT_TRUE(build_mirror_map(sk, &map, &error)) << error;
  for (int j = 0; j < sk.num_joints(); ++j)
    EXPECT_TRUE(is_diagonal(map.reflection[j], -1, 1, 1)) << sk.names[j];
  const Clip c = test::random_clip(sk, 12, 11);
  Clip m = c;
  ASSERT_TRUE(mirror(&m, &error)) << error;
  EXPECT_TRUE(m.valid());
  expect_mirror_image(c, m, 2e-3f);
  ASSERT_TRUE(mirror(&m, &error));
  expect_same_clip(c, m);
}

TEST(Mirror, BandaiLikeFramesGetPerJointReflections) {
  const Skeleton sk = test::bandai_like_skeleton();
  MirrorMap map;
  std::string error;
  ASSERT_TRUE(build_mirror_map(sk, &map, &error)) << error;
  // Hips' left is local Y, the spine's local Z; limbs are behaviour-mirrored.
  EXPECT_TRUE(is_diagonal(map.reflection[sk.find("Hips")], 1, -1, 1));
  for (const char* centre : {"Spine", "Chest", "Neck", "Head"}) {
    EXPECT_TRUE(is_diagonal(map.reflection[sk.find(centre)], 1, 1, -1)) << centre;
  }
  for (const char* side : {"Shoulder_L", "UpperArm_R", "Hand_L", "UpperLeg_R", "Toes_L"}) {
    EXPECT_TRUE(is_diagonal(map.reflection[sk.find(side)], -1, -1, -1)) << side;
  }
  const Clip c = test::random_clip(sk, 12, 12);
  Clip m = c;
  ASSERT_TRUE(mirror(&m, &error)) << error;
  expect_mirror_image(c, m, 0.06f);  // the rig itself is asymmetric by 0.04 cm
  // Behaviour-mirrored limbs: a left joint's mirrored rotation is the right one's.
  for (int f = 0; f < c.num_frames; ++f) {
    EXPECT_TRUE(same_rotation(m.frame_rotations(f)[sk.find("LowerArm_L")],
                              c.frame_rotations(f)[sk.find("LowerArm_R")], 1e-5f));
  }
  ASSERT_TRUE(mirror(&m, &error));
  expect_same_clip(c, m);
}

TEST(Mirror, RigPosedAtAnAngleUsesTheTurnedPlane) {
  const Skeleton sk = test::turned_skeleton(test::world_aligned_skeleton(), 0.7f);
  const Clip c = test::random_clip(sk, 8, 13);
  Clip m = c;
  std::string error;
  ASSERT_TRUE(mirror(&m, &error)) << error;
  expect_mirror_image(c, m, 2e-3f);
  ASSERT_TRUE(mirror(&m, &error));
  expect_same_clip(c, m);
}

TEST(Mirror, NegatesTheHeading) {
  for (const Skeleton& sk : {test::world_aligned_skeleton(), test::bandai_like_skeleton()}) {
    const Clip c = test::random_clip(sk, 40, 14);
    Clip m = c;
    ASSERT_TRUE(mirror(&m, nullptr));
    const std::vector<float> a = clip_headings(c), b = clip_headings(m);
    const HeadingAxis axis = heading_axis(sk);
    ASSERT_EQ(axis.anchor, 0);
    for (int f = 0; f < c.num_frames; ++f) {
      // Skip poses lying on the side, where the heading is ill-conditioned.
      const Vec3 l = c.frame_rotations(f)[0] * axis.left;
      if (std::hypot(l.x, l.z) < 0.3f) continue;
      EXPECT_NEAR(wrap_angle(a[f] + b[f]), 0.0f, 1e-4f) << f;
    }
  }
}

TEST(Mirror, RefusesAnAsymmetricRig) {
  Skeleton sk = test::world_aligned_skeleton();
  sk.offsets[sk.find("LeftForeArm")] = Vec3(30, 0, 0);  // a left upper arm 3 cm longer
  Clip c = test::still_clip(sk, 2);
  std::string error;
  EXPECT_FALSE(mirror(&c, &error));
  EXPECT_NE(error.find("LeftArm"), std::string::npos) << error;
  EXPECT_NE(error.find("not mirror-symmetric"), std::string::npos) << error;
}

TEST(Mirror, RefusesARigWithoutSides) {
  Skeleton sk;
  test::add_joint(&sk, "Root", "", Vec3(0));
  test::add_joint(&sk, "Tail", "Root", Vec3(0, 0, -10));
  Clip c = test::still_clip(sk, 2);
  std::string error;
  EXPECT_FALSE(mirror(&c, &error));
  EXPECT_FALSE(error.empty());
}

// The default body (core/character): surface nets close a sphere with the
// right volume and outward faces; the mannequin stands in an A-pose on our
// rig and on a CMU-style one, is closed, its weights are the nearest bones',
// and skinned onto a walking clip's poses it stays on its bones.
#include "character/mannequin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "bvh/bvh.h"
#include "capture_walk.h"
#include "character/surface_nets.h"
#include "clip_fixtures.h"

namespace mofa {
namespace {

// Edges used by one triangle only: holes (0 for a closed mesh; surface nets
// may pinch two sheets at one edge where pieces touch, which is no hole).
int open_edges(const std::vector<uint32_t>& idx) {
  std::map<std::pair<uint32_t, uint32_t>, int> count;
  for (size_t t = 0; t < idx.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      uint32_t a = idx[t + e], b = idx[t + (e + 1) % 3];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  int bad = 0;
  for (const auto& [edge, n] : count) bad += n % 2 != 0;
  return bad;
}

// Signed volume by the divergence theorem: positive when faces wind outward.
double volume(const std::vector<Vec3>& p, const std::vector<uint32_t>& idx) {
  double v = 0.0;
  for (size_t t = 0; t < idx.size(); t += 3)
    v += glm::dot(p[idx[t]], glm::cross(p[idx[t + 1]], p[idx[t + 2]])) / 6.0;
  return v;
}

TEST(SurfaceNets, SphereIsClosedWithItsVolumeAndOutwardNormals) {
  const float r = 10.0f;
  const TriangleMesh m = surface_nets([&](const Vec3& p) { return glm::length(p - Vec3(1, 2, 3)) - r; },
                                      Vec3(-12), Vec3(14), 1.0f);
  ASSERT_GT(m.indices.size(), 300u);
  EXPECT_EQ(open_edges(m.indices), 0);
  const double want = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(volume(m.positions, m.indices), want, 0.02 * want);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_NEAR(glm::length(m.positions[v] - Vec3(1, 2, 3)), r, 0.05f);
    EXPECT_GT(glm::dot(m.normals[v], glm::normalize(m.positions[v] - Vec3(1, 2, 3))), 0.99f);
  }
}

void expect_stands(const Character& c, const char* hips, const char* head, const char* hand_l,
                   const char* hand_r, const char* foot_l, const char* toe_l) {
  const Skeleton& sk = c.skeleton;
  auto at = [&](const char* n) {
    const int j = sk.find(n);
    EXPECT_GE(j, 0) << n;
    return j >= 0 ? c.bind_positions[j] : Vec3(0.0f);
  };
  EXPECT_GT(at(head).y, at(hips).y + 30.0f);
  EXPECT_GT(at(hand_l).x, at(hips).x + 30.0f);  // left is +X when facing +Z
  EXPECT_LT(at(hand_r).x, at(hips).x - 30.0f);
  EXPECT_LT(at(hand_l).y, at(head).y - 40.0f);  // arms down, not out
  EXPECT_GT(at(toe_l).z, at(foot_l).z + 5.0f);  // feet forward
  Vec3 lo(1e9f), hi(-1e9f);
  for (const Vec3& p : c.mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  EXPECT_NEAR(lo.y, 0.0f, 3.0f);  // on the ground
  EXPECT_GT(hi.y - lo.y, 150.0f);
  EXPECT_GT(hi.x - lo.x, hi.z - lo.z);
}

TEST(Mannequin, StandsClosedAndWeightedOnOurRig) {
  const Clip clip = test::capture_walk();
  Character c;
  std::string error;
  ASSERT_TRUE(make_mannequin(clip.skeleton, &c, &error)) << error;
  ASSERT_TRUE(c.valid(&error)) << error;
  expect_stands(c, "Hips", "Head", "Hand_L", "Hand_R", "Foot_L", "Toes_L");
  EXPECT_EQ(open_edges(c.mesh.indices), 0);
  EXPECT_GT(volume(c.mesh.positions, c.mesh.indices), 0.0);
  // A vertex near the left hand follows the left hand only.
  const int hand = c.skeleton.find("Hand_L");
  size_t nearest = 0;
  for (size_t v = 0; v < c.mesh.num_vertices(); ++v)
    if (glm::length(c.mesh.positions[v] - c.bind_positions[hand]) <
        glm::length(c.mesh.positions[nearest] - c.bind_positions[hand]))
      nearest = v;
  float w_arm = 0.0f;
  for (int k = 0; k < 4; ++k) {
    const std::string& n = c.skeleton.names[c.mesh.joints[nearest][k]];
    if (c.mesh.weights[nearest][k] > 0.0f && (n == "Hand_L" || n == "LowerArm_L"))
      w_arm += c.mesh.weights[nearest][k];
  }
  EXPECT_GT(w_arm, 0.99f);
}

TEST(Mannequin, SkinnedOntoAWalkItStaysOnItsBones) {
  const Clip clip = test::capture_walk();
  Character c;
  std::string error;
  ASSERT_TRUE(make_mannequin(clip.skeleton, &c, &error)) << error;
  const int J = clip.num_joints();
  std::vector<glm::mat4> m;
  // The bind pose itself: every matrix the identity.
  skinning_matrices(c, c.bind_positions.data(), c.bind_rotations.data(), &m);
  const std::vector<Vec3> same = skin_positions(c, m);
  for (size_t v = 0; v < same.size(); v += 97)
    EXPECT_NEAR(glm::length(same[v] - c.mesh.positions[v]), 0.0f, 1e-3f);
  // A vertex bound to one joint keeps its distance from that joint.
  auto bone_distance = [&](const Vec3* p, int j, const Vec3& x) {  // to the bone from j's parent to j
    const Vec3 a = p[c.skeleton.parents[j]], ab = p[j] - a;
    const float t =
        glm::dot(ab, ab) > 0 ? std::clamp(glm::dot(x - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f) : 0.0f;
    return glm::length(x - (a + t * ab));
  };
  std::vector<Vec3> gp(J);
  std::vector<Quat> gr(J);
  for (int f : {clip.num_frames / 4, clip.num_frames / 2, clip.num_frames - 1}) {
    forward_kinematics(clip.skeleton, clip.frame_rotations(f), clip.root_positions[f], gp.data(), gr.data());
    skinning_matrices(c, gp.data(), gr.data(), &m);
    const std::vector<Vec3> posed = skin_positions(c, m);
    double sum = 0.0;
    int n = 0;
    for (size_t v = 0; v < posed.size(); ++v) {
      if (c.mesh.weights[v][0] < 0.999f) continue;  // rigid vertices: their bone moves them exactly
      const int j = c.mesh.joints[v][0];
      sum +=
          std::fabs(glm::length(posed[v] - gp[j]) - glm::length(c.mesh.positions[v] - c.bind_positions[j]));
      ++n;
    }
    ASSERT_GT(n, 100);
    EXPECT_LT(sum / n, 0.01) << "frame " << f;
    // Every vertex, blended ones too, stays near the posed skeleton: none
    // follows the wrong limb.
    float worst = 0.0f;
    for (const Vec3& x : posed) {
      float near = 1e9f;
      for (int j = 1; j < J; ++j) near = std::min(near, bone_distance(gp.data(), j, x));
      worst = std::max(worst, near);
    }
    EXPECT_LT(worst, 30.0f) << "frame " << f;
  }
}

TEST(Mannequin, FitsACmuStyleRigAndRefusesOneWithoutLegs) {
  Clip cmu;
  std::string error;
  ASSERT_TRUE(load_bvh_clip(std::string(MOFA_TEST_DATA) + "/rigs/cmu_style.bvh", &cmu, &error)) << error;
  Character c;
  ASSERT_TRUE(make_mannequin(cmu.skeleton, &c, &error)) << error;
  expect_stands(c, "Hips", "Head", "LeftHand", "RightHand", "LeftFoot", "LeftToeBase");
  EXPECT_EQ(open_edges(c.mesh.indices), 0);

  Skeleton arms;
  test::add_joint(&arms, "Hips", "", Vec3(0, 90, 0));
  test::add_joint(&arms, "Spine", "Hips", Vec3(0, 20, 0));
  EXPECT_FALSE(make_mannequin(arms, &c, &error));
  EXPECT_NE(error.find("upper_leg.L"), std::string::npos) << error;
}

}  // namespace
}  // namespace mofa

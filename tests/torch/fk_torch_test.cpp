#include "skeleton/fk_torch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "math/rotation.h"
#include "skeleton/skeleton.h"

namespace mofa {
namespace {

// A 24-joint humanoid in depth-first order, offsets in cm (SMPL-like).
Skeleton humanoid() {
  struct J {
    const char* name;
    int parent;
    Vec3 offset;
  };
  const J joints[] = {
      {"Hips", -1, {0, 0, 0}},          {"Spine", 0, {0, 10, -2}},
      {"Spine1", 1, {0, 13, 1}},        {"Spine2", 2, {0, 14, 2}},
      {"Neck", 3, {0, 22, -3}},         {"Head", 4, {0, 9, 5}},
      {"LeftShoulder", 3, {7, 14, -1}}, {"LeftArm", 6, {12, 1, -1}},
      {"LeftForeArm", 7, {26, 0, -1}},  {"LeftHand", 8, {25, 1, 0}},
      {"LeftHandIndex", 9, {9, -1, 1}}, {"RightShoulder", 3, {-7, 14, -1}},
      {"RightArm", 11, {-12, 1, -1}},   {"RightForeArm", 12, {-26, 0, -1}},
      {"RightHand", 13, {-25, 1, 0}},   {"RightHandIndex", 14, {-9, -1, 1}},
      {"LeftUpLeg", 0, {9, -8, 0}},     {"LeftLeg", 16, {2, -40, 0}},
      {"LeftFoot", 17, {-1, -42, -4}},  {"LeftToeBase", 18, {1, -6, 13}},
      {"RightUpLeg", 0, {-9, -8, 0}},   {"RightLeg", 20, {-2, -40, 0}},
      {"RightFoot", 21, {1, -42, -4}},  {"RightToeBase", 22, {-1, -6, 13}},
  };
  Skeleton s;
  for (const J& j : joints) {
    s.names.push_back(j.name);
    s.parents.push_back(j.parent);
    s.offsets.push_back(j.offset);
    s.end_sites.push_back(Vec3(0));
    s.has_end_site.push_back(0);
  }
  return s;
}

Quat random_quat(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return glm::normalize(Quat(n(rng), n(rng), n(rng), n(rng)));
}

// Row-major (3, 3) from a column-major glm matrix: t[r][c] = m[c][r].
void write_rotmat(const Mat3& m, double* out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[r * 3 + c] = m[c][r];
  }
}

TEST(FkTorch, MatchesGlmOnRandomPoses) {
  const Skeleton s = humanoid();
  ASSERT_TRUE(s.valid());
  const int J = s.num_joints();
  const int B = 64;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> root(-100.0f, 100.0f);

  std::vector<Quat> local(B * J);
  std::vector<Vec3> roots(B);
  for (Quat& q : local) q = random_quat(rng);
  for (Vec3& r : roots) r = Vec3(root(rng), 0.1f * root(rng) + 90.0f, root(rng));

  torch::Tensor rotmats = torch::empty({B, J, 3, 3}, torch::kFloat64);  // (B, J, 3, 3)
  torch::Tensor root_t = torch::empty({B, 3}, torch::kFloat64);         // (B, 3)
  for (int b = 0; b < B; ++b) {
    for (int j = 0; j < J; ++j) {
      write_rotmat(mat3_from_quat(local[b * J + j]), rotmats[b][j].data_ptr<double>());
    }
    for (int k = 0; k < 3; ++k) root_t[b][k] = roots[b][k];
  }
  std::vector<Vec3> expected(B * J);
  for (int b = 0; b < B; ++b) {
    forward_kinematics(s, local.data() + b * J, roots[b], expected.data() + b * J, nullptr);
  }
  // Max |torch - glm| over all joints, cm.
  auto max_error = [&](const torch::Tensor& pos) {  // pos (B, J, 3)
    const torch::Tensor p = pos.to(torch::kFloat64).contiguous();
    const auto acc = p.accessor<double, 3>();
    double err = 0;
    for (int b = 0; b < B; ++b) {
      for (int j = 0; j < J; ++j) {
        for (int k = 0; k < 3; ++k)
          err = std::max(err, std::abs(acc[b][j][k] - expected[b * J + j][k]));
      }
    }
    return err;
  };

  // The 1e-4 cm check runs the torch side in float64. GLM's float FK is
  // itself only good to ~8e-5 cm here (joints ~100 cm from the root, where a
  // float's spacing is ~1e-5 cm, after a chain of 8 additions), so float32
  // torch adds rounding of its own and only fits 1e-4 by luck of the seed.
  const torch::Tensor pos = forward_kinematics_torch(s, rotmats, root_t);  // (B, J, 3)
  ASSERT_EQ(pos.sizes(), (std::vector<int64_t>{B, J, 3}));
  ASSERT_EQ(pos.scalar_type(), torch::kFloat64);
  EXPECT_LT(max_error(pos), 1e-4) << "cm, float64";

  const torch::Tensor pos32 =
      forward_kinematics_torch(s, rotmats.to(torch::kFloat32), root_t.to(torch::kFloat32));
  EXPECT_EQ(pos32.scalar_type(), torch::kFloat32);
  EXPECT_LT(max_error(pos32), 2e-4) << "cm, float32";

  // Unbatched input (J, 3, 3), (3) works the same.
  const torch::Tensor one = forward_kinematics_torch(s, rotmats[3], root_t[3]);  // (J, 3)
  EXPECT_LT((one - pos[3]).abs().max().item<double>(), 1e-9);
}

TEST(FkTorch, Rot6MatchesGlmAndRoundTrips) {
  torch::manual_seed(0);
  const torch::Tensor r6 = torch::randn({2, 500, 6}, torch::kFloat64);  // (2, 500, 6)
  const torch::Tensor m = rotmat_from_rot6(r6);                         // (2, 500, 3, 3)
  ASSERT_EQ(m.sizes(), (std::vector<int64_t>{2, 500, 3, 3}));
  // Orthonormal with det +1.
  const torch::Tensor eye = torch::eye(3, torch::kFloat64);
  EXPECT_LT((torch::matmul(m.transpose(-1, -2), m) - eye).abs().max().item<double>(), 1e-12);
  EXPECT_LT((torch::linalg::det(m) - 1).abs().max().item<double>(), 1e-12);
  // Round trip through the matrix is exact on rotation 6D.
  const torch::Tensor r6_rot = rot6_from_rotmat(m);  // (2, 500, 6)
  EXPECT_LT((rotmat_from_rot6(r6_rot) - m).abs().max().item<double>(), 1e-12);
  EXPECT_LT((rot6_from_rotmat(rotmat_from_rot6(r6_rot)) - r6_rot).abs().max().item<double>(),
            1e-12);

  // Same matrix as mat3_from_rot6, column for column.
  const torch::Tensor r6f = r6.to(torch::kFloat32).reshape({-1, 6}).contiguous();  // (1000, 6)
  const torch::Tensor mf = m.reshape({-1, 3, 3});                                  // (1000, 3, 3)
  const auto a6 = r6f.accessor<float, 2>();
  const auto am = mf.accessor<double, 3>();
  double max_err = 0;
  for (int i = 0; i < r6f.size(0); ++i) {
    Rot6 r;
    for (int k = 0; k < 6; ++k) r[k] = a6[i][k];
    const Mat3 g = mat3_from_rot6(r);
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col)
        max_err = std::max(max_err, std::abs(am[i][row][col] - g[col][row]));
    }
    const Rot6 back = rot6_from_mat3(g);
    const torch::Tensor t = rot6_from_rotmat(mf[i]);  // (6)
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(t[k].item<double>(), back[k], 1e-5);
    if (i > 20) break;  // the element-wise loop above is the slow part
  }
  EXPECT_LT(max_err, 1e-5);
}

TEST(FkTorch, GradientsFlow) {
  const Skeleton s = humanoid();
  torch::manual_seed(1);
  const int J = s.num_joints();
  for (auto dtype : {torch::kFloat32, torch::kFloat64}) {
    const torch::Tensor r6 = torch::randn({4, J, 6}, dtype).requires_grad_(true);       // (4, J, 6)
    const torch::Tensor root = torch::randn({4, 3}, dtype).requires_grad_(true);        // (4, 3)
    const torch::Tensor pos = forward_kinematics_torch(s, rotmat_from_rot6(r6), root);  // (4, J, 3)
    const torch::Tensor target = torch::randn({4, J, 3}, dtype) * 50;                   // (4, J, 3)
    const torch::Tensor loss = (pos - target).pow(2).mean();                            // ()
    loss.backward();
    ASSERT_TRUE(r6.grad().defined());
    ASSERT_TRUE(root.grad().defined());
    EXPECT_TRUE(torch::isfinite(r6.grad()).all().item<bool>());
    EXPECT_TRUE(torch::isfinite(root.grad()).all().item<bool>());
    EXPECT_GT(r6.grad().abs().sum().item<double>(), 0.0);
    EXPECT_GT(root.grad().abs().sum().item<double>(), 0.0);
    // Every non-leaf joint's rotation moves some joint, so gets a gradient.
    const torch::Tensor per_joint = r6.grad().abs().sum(std::vector<int64_t>{0, 2});  // (J)
    for (int j = 0; j < J; ++j) {
      const bool has_child = std::find(s.parents.begin(), s.parents.end(), j) != s.parents.end();
      if (has_child) EXPECT_GT(per_joint[j].item<double>(), 0.0) << s.names[j];
    }
  }
}

// A finite-difference check in float64 on a few coordinates.
TEST(FkTorch, GradientMatchesFiniteDifference) {
  const Skeleton s = humanoid();
  torch::manual_seed(2);
  const int J = s.num_joints();
  const torch::Tensor r6 = torch::randn({J, 6}, torch::kFloat64).requires_grad_(true);  // (J, 6)
  const torch::Tensor root = torch::zeros({3}, torch::kFloat64);                        // (3)
  auto f = [&](const torch::Tensor& x) {
    return forward_kinematics_torch(s, rotmat_from_rot6(x), root).select(0, J - 1).sum();  // ()
  };
  f(r6).backward();
  const torch::Tensor grad = r6.grad();  // (J, 6)
  for (int j : {0, 3, 20, 22}) {
    for (int k : {0, 4}) {
      torch::NoGradGuard no_grad;
      const double h = 1e-6;
      torch::Tensor xp = r6.detach().clone(), xm = r6.detach().clone();
      xp[j][k] += h;
      xm[j][k] -= h;
      const double fd = (f(xp).item<double>() - f(xm).item<double>()) / (2 * h);
      EXPECT_NEAR(grad[j][k].item<double>(), fd, 1e-4 * std::max(1.0, std::abs(fd)))
          << j << "," << k;
    }
  }
}

}  // namespace
}  // namespace mofa

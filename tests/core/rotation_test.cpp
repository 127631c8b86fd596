#include "math/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mofa {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr int kSamples = 5000;
const char* const kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

// Uniform on SO(3): a normalised 4D Gaussian.
Quat random_quat(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return glm::normalize(Quat(n(rng), n(rng), n(rng), n(rng)));
}

std::vector<Quat> random_quats(uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Quat> out;
  for (int i = 0; i < kSamples; ++i) out.push_back(random_quat(rng));
  return out;
}

float max_abs_diff(const Mat3& a, const Mat3& b) {
  float d = 0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  }
  return d;
}

Mat3 axis_matrix(int axis, float t) {
  const float c = std::cos(t), s = std::sin(t);
  Mat3 m(1.0f);  // columns
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  m[i][i] = c;
  m[i][j] = s;
  m[j][i] = -s;
  m[j][j] = c;
  return m;
}

EulerOrder order_of(const char* name) {
  EulerOrder order;
  EXPECT_TRUE(parse_euler_order(name, &order)) << name;
  return order;
}

TEST(Rotation, QuatMat3RoundTrip) {
  for (const Quat& q : random_quats(1)) {
    const Mat3 m = mat3_from_quat(q);
    EXPECT_LT(max_abs_diff(m, glm::mat3_cast(q)), 1e-6f);
    const Quat back = quat_from_mat3(m);
    EXPECT_GE(back.w, 0.0f);
    EXPECT_TRUE(same_rotation(q, back)) << rotation_distance(q, back);
    EXPECT_LT(max_abs_diff(mat3_from_quat(back), m), 1e-5f);
  }
}

// Shepperd's branches: rotations by ~pi about each axis make w ~ 0 and a
// single diagonal entry dominant.
TEST(Rotation, QuatFromMat3NearHalfTurns) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> jitter(-1e-3f, 1e-3f);
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < 200; ++i) {
      Vec3 v(jitter(rng), jitter(rng), jitter(rng));
      v[axis] = 1.0f;
      const Quat q = quat_from_axis_angle(glm::normalize(v), kPi - std::abs(jitter(rng)));
      const Quat back = quat_from_mat3(mat3_from_quat(q));
      EXPECT_TRUE(same_rotation(q, back)) << rotation_distance(q, back);
      EXPECT_NEAR(glm::length(back), 1.0f, 1e-6f);
    }
  }
  EXPECT_TRUE(same_rotation(quat_from_mat3(Mat3(1.0f)), Quat(1, 0, 0, 0)));
}

TEST(Rotation, Rot6RoundTrips) {
  for (const Quat& q : random_quats(3)) {
    const Mat3 m = mat3_from_quat(q);
    const Rot6 r = rot6_from_mat3(m);
    EXPECT_EQ(r[0], m[0][0]);  // first column, then second
    EXPECT_EQ(r[5], m[1][2]);
    EXPECT_LT(max_abs_diff(mat3_from_rot6(r), m), 1e-5f);
    const Quat back = quat_from_rot6(rot6_from_quat(q));
    EXPECT_TRUE(same_rotation(q, back)) << rotation_distance(q, back);
  }
}

TEST(Rotation, Rot6OfNonOrthonormalInputIsARotation) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  for (int i = 0; i < kSamples; ++i) {
    Rot6 r;
    for (float& v : r) v = u(rng);
    const Mat3 m = mat3_from_rot6(r);
    EXPECT_LT(max_abs_diff(glm::transpose(m) * m, Mat3(1.0f)), 1e-5f);
    EXPECT_NEAR(glm::determinant(m), 1.0f, 1e-5f);
    // Gram-Schmidt keeps the first column's direction.
    const Vec3 a(r[0], r[1], r[2]);
    EXPECT_LT(glm::length(m[0] - glm::normalize(a)), 1e-5f);
  }
  // Degenerate halves still give a rotation, not NaN.
  for (const Rot6& r : {Rot6{0, 0, 0, 0, 0, 0}, Rot6{1, 2, 3, 2, 4, 6}}) {
    const Mat3 m = mat3_from_rot6(r);
    EXPECT_NEAR(glm::determinant(m), 1.0f, 1e-5f);
  }
}

TEST(Rotation, EulerMatchesAxisMatrixProduct) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-kPi, kPi);
  for (const char* name : kOrders) {
    const EulerOrder order = order_of(name);
    EXPECT_EQ(order.name(), name);
    for (int i = 0; i < 500; ++i) {
      const Vec3 angles(u(rng), u(rng), u(rng));
      const Mat3 expected = axis_matrix(order.axes[0], angles[0]) *
                            axis_matrix(order.axes[1], angles[1]) *
                            axis_matrix(order.axes[2], angles[2]);
      EXPECT_LT(max_abs_diff(mat3_from_quat(quat_from_euler(angles, order)), expected), 1e-5f)
          << name;
    }
  }
  // The BVH convention spelled out: ZXY (a, b, c) = Rz(a) Rx(b) Ry(c).
  const Vec3 angles(0.3f, -0.7f, 1.1f);
  const Quat q = quat_from_axis_angle(Vec3(0, 0, 1), angles[0]) *
                 quat_from_axis_angle(Vec3(1, 0, 0), angles[1]) *
                 quat_from_axis_angle(Vec3(0, 1, 0), angles[2]);
  EXPECT_TRUE(same_rotation(quat_from_euler(angles, EulerOrder{}), q));
}

TEST(Rotation, EulerRoundTripAllOrders) {
  const std::vector<Quat> quats = random_quats(6);
  for (const char* name : kOrders) {
    const EulerOrder order = order_of(name);
    for (const Quat& q : quats) {
      const Vec3 e = euler_from_quat(q, order);
      EXPECT_GT(e[0], -kPi);
      EXPECT_LE(e[0], kPi);
      EXPECT_GE(e[1], -kPi / 2);
      EXPECT_LE(e[1], kPi / 2);
      EXPECT_GT(e[2], -kPi);
      EXPECT_LE(e[2], kPi);
      const Quat back = quat_from_euler(e, order);
      EXPECT_TRUE(same_rotation(q, back)) << name << " " << rotation_distance(q, back);
    }
  }
}

TEST(Rotation, EulerAnglesRoundTripAwayFromGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> outer(-3.1f, 3.1f);
  std::uniform_real_distribution<float> middle(-1.4f, 1.4f);
  for (const char* name : kOrders) {
    const EulerOrder order = order_of(name);
    for (int i = 0; i < 1000; ++i) {
      const Vec3 angles(outer(rng), middle(rng), outer(rng));
      const Vec3 back = euler_from_quat(quat_from_euler(angles, order), order);
      EXPECT_LT(glm::length(back - angles), 1e-5f) << name;
    }
  }
}

TEST(Rotation, EulerGimbalLockReproducesRotation) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> outer(-kPi, kPi);
  std::uniform_real_distribution<float> tiny(-1e-4f, 1e-4f);
  for (const char* name : kOrders) {
    const EulerOrder order = order_of(name);
    for (float middle : {kPi / 2, -kPi / 2}) {
      for (int i = 0; i < 300; ++i) {
        // Exactly at lock and a hair off it.
        const float b = i % 2 ? middle : middle + tiny(rng);
        const Quat q = quat_from_euler(Vec3(outer(rng), b, outer(rng)), order);
        const Vec3 e = euler_from_quat(q, order);
        EXPECT_TRUE(std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.z));
        const Quat back = quat_from_euler(e, order);
        EXPECT_TRUE(same_rotation(q, back)) << name << " " << rotation_distance(q, back);
      }
    }
  }
}

TEST(Rotation, SameRotationTreatsNegatedQuatAsEqual) {
  for (const Quat& q : random_quats(9)) {
    EXPECT_TRUE(same_rotation(q, -q));
    EXPECT_LT(rotation_distance(q, -q), 1e-6f);
  }
  const Quat a = quat_from_yaw(0.0f), b = quat_from_yaw(1e-3f);
  EXPECT_NEAR(rotation_distance(a, b), 1e-3f, 1e-7f);  // small angles stay exact
  EXPECT_FALSE(same_rotation(a, b));
  EXPECT_NEAR(rotation_distance(quat_from_yaw(0.0f), quat_from_yaw(kPi)), kPi, 1e-6f);
}

TEST(Rotation, Slerp) {
  const std::vector<Quat> as = random_quats(10), bs = random_quats(11);
  for (size_t i = 0; i < as.size(); ++i) {
    const Quat& a = as[i];
    const Quat& b = bs[i];
    EXPECT_TRUE(same_rotation(slerp(a, b, 0.0f), a));
    EXPECT_TRUE(same_rotation(slerp(a, b, 1.0f), b));
    // Halfway along the shorter arc, whichever sign b has.
    const float total = rotation_distance(a, b);
    for (const Quat& bb : {b, -b}) {
      const Quat mid = slerp(a, bb, 0.5f);
      EXPECT_NEAR(glm::length(mid), 1.0f, 1e-6f);
      EXPECT_NEAR(rotation_distance(a, mid), 0.5f * total, 1e-5f);
      EXPECT_NEAR(rotation_distance(mid, b), 0.5f * total, 1e-5f);
      EXPECT_NEAR(rotation_distance(a, slerp(a, bb, 0.25f)), 0.25f * total, 1e-5f);
    }
  }
  // Nearly equal quaternions take the nlerp path.
  const Quat a = quat_from_yaw(0.1f), b = quat_from_yaw(0.1f + 1e-4f);
  EXPECT_TRUE(same_rotation(slerp(a, b, 0.5f), quat_from_yaw(0.1f + 0.5e-4f), 1e-6f));
  EXPECT_TRUE(same_rotation(slerp(a, a, 0.3f), a));
  EXPECT_TRUE(same_rotation(slerp(a, -a, 0.3f), a));
}

TEST(Rotation, ParseEulerOrder) {
  EulerOrder order;
  ASSERT_TRUE(parse_euler_order("ZXY", &order));
  EXPECT_EQ(order.axes, (std::array<int, 3>{2, 0, 1}));
  ASSERT_TRUE(parse_euler_order("xyz", &order));
  EXPECT_EQ(order.axes, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(order.name(), "XYZ");
  for (const char* bad : {"XXY", "XY", "ABC", "", "XYZW", "ZXYZ"}) {
    EulerOrder untouched;
    EXPECT_FALSE(parse_euler_order(bad, &untouched)) << bad;
    EXPECT_EQ(untouched.axes, (std::array<int, 3>{2, 0, 1})) << bad;
  }
  EXPECT_EQ(EulerOrder{}.name(), "ZXY");
}

TEST(Rotation, YawTurnsPlusZToPlusX) {
  const Vec3 v = mat3_from_quat(quat_from_yaw(kPi / 2)) * Vec3(0, 0, 1);
  EXPECT_NEAR(v.x, 1.0f, 1e-6f);
  EXPECT_NEAR(v.y, 0.0f, 1e-6f);
  EXPECT_NEAR(v.z, 0.0f, 1e-6f);
  const Vec3 w = quat_from_yaw(kPi / 2) * Vec3(0, 0, 1);  // GLM's quat * vec agrees
  EXPECT_NEAR(w.x, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace mofa

// Conversions work in double internally: the inputs are float, but extracting
// angles or a quaternion from a matrix loses precision near the branch points
// (gimbal lock, w ~ 0) and the round trips are tested to 1e-5.
#include "math/rotation.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mofa {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Row-major double matrix, r[row][col]; only used inside this file.
struct Mat3d {
  double r[3][3];
};

Mat3d mat3d_from_quat(const Quat& q_in) {
  double w = q_in.w, x = q_in.x, y = q_in.y, z = q_in.z;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  assert(n > 0.0);
  w /= n, x /= n, y /= n, z /= n;
  Mat3d m;
  m.r[0][0] = 1 - 2 * (y * y + z * z);
  m.r[0][1] = 2 * (x * y - w * z);
  m.r[0][2] = 2 * (x * z + w * y);
  m.r[1][0] = 2 * (x * y + w * z);
  m.r[1][1] = 1 - 2 * (x * x + z * z);
  m.r[1][2] = 2 * (y * z - w * x);
  m.r[2][0] = 2 * (x * z - w * y);
  m.r[2][1] = 2 * (y * z + w * x);
  m.r[2][2] = 1 - 2 * (x * x + y * y);
  return m;
}

// Shepperd: pick the largest of 4w^2, 4x^2, 4y^2, 4z^2 (all read off the
// diagonal) as the divisor so it is never close to zero.
Quat quat_from_mat3d(const Mat3d& md) {
  const auto& m = md.r;
  const double tr = m[0][0] + m[1][1] + m[2][2];
  double w, x, y, z;
  if (tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2]) {
    const double s = 2.0 * std::sqrt(std::max(1.0 + tr, 0.0));  // 4w
    w = 0.25 * s;
    x = (m[2][1] - m[1][2]) / s;
    y = (m[0][2] - m[2][0]) / s;
    z = (m[1][0] - m[0][1]) / s;
  } else if (m[0][0] >= m[1][1] && m[0][0] >= m[2][2]) {
    const double s = 2.0 * std::sqrt(std::max(1.0 + m[0][0] - m[1][1] - m[2][2], 0.0));  // 4x
    w = (m[2][1] - m[1][2]) / s;
    x = 0.25 * s;
    y = (m[0][1] + m[1][0]) / s;
    z = (m[0][2] + m[2][0]) / s;
  } else if (m[1][1] >= m[2][2]) {
    const double s = 2.0 * std::sqrt(std::max(1.0 - m[0][0] + m[1][1] - m[2][2], 0.0));  // 4y
    w = (m[0][2] - m[2][0]) / s;
    x = (m[0][1] + m[1][0]) / s;
    y = 0.25 * s;
    z = (m[1][2] + m[2][1]) / s;
  } else {
    const double s = 2.0 * std::sqrt(std::max(1.0 - m[0][0] - m[1][1] + m[2][2], 0.0));  // 4z
    w = (m[1][0] - m[0][1]) / s;
    x = (m[0][2] + m[2][0]) / s;
    y = (m[1][2] + m[2][1]) / s;
    z = 0.25 * s;
  }
  if (w < 0) w = -w, x = -x, y = -y, z = -z;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  return Quat(static_cast<float>(w / n), static_cast<float>(x / n), static_cast<float>(y / n),
              static_cast<float>(z / n));
}

// +1 when (i, j, k) is a cyclic permutation of (X, Y, Z), -1 otherwise; it
// flips the signs of the off-diagonal terms used to read the angles back.
double order_parity(const EulerOrder& order) {
  const auto& a = order.axes;
  return ((a[1] - a[0] + 3) % 3 == 1) ? 1.0 : -1.0;
}

float wrap_angle(double a) {
  // atan2 can return -pi; the contract is (-pi, pi].
  if (a <= -kPi) a += 2 * kPi;
  return static_cast<float>(a);
}

bool valid_order(const EulerOrder& order) {
  const auto& a = order.axes;
  for (int v : a) {
    if (v < 0 || v > 2) return false;
  }
  return a[0] != a[1] && a[1] != a[2] && a[0] != a[2];
}

}  // namespace

std::string EulerOrder::name() const {
  std::string s;
  for (int a : axes) s += (a >= 0 && a <= 2) ? "XYZ"[a] : '?';
  return s;
}

bool parse_euler_order(const std::string& text, EulerOrder* out) {
  if (text.size() != 3) return false;
  EulerOrder order;
  for (int i = 0; i < 3; ++i) {
    const char c = text[i];
    if (c == 'X' || c == 'x') {
      order.axes[i] = 0;
    } else if (c == 'Y' || c == 'y') {
      order.axes[i] = 1;
    } else if (c == 'Z' || c == 'z') {
      order.axes[i] = 2;
    } else {
      return false;
    }
  }
  if (!valid_order(order)) return false;
  if (out) *out = order;
  return true;
}

Quat quat_from_axis_angle(const Vec3& unit_axis, float radians) {
  const float h = 0.5f * radians;
  const float s = std::sin(h);
  return Quat(std::cos(h), unit_axis.x * s, unit_axis.y * s, unit_axis.z * s);
}

Quat quat_from_euler(const Vec3& angles, const EulerOrder& order) {
  assert(valid_order(order));
  Quat q(1, 0, 0, 0);
  for (int i = 0; i < 3; ++i) {
    Vec3 axis(0.0f);
    axis[order.axes[i]] = 1.0f;
    q = q * quat_from_axis_angle(axis, angles[i]);  // leftmost factor first
  }
  return glm::normalize(q);
}

// R = Ri(a) Rj(b) Rk(c) gives R(i,k) = s sin b, R(j,k) = -s sin a cos b,
// R(k,k) = cos a cos b, R(i,i)^2 + R(i,j)^2 = cos^2 b, where s is the order's
// parity. c is then read from Ri(a)^T R = Rj(b) Rk(c), whose row j is
// (.., s sin c at i, cos c at j): that makes c compensate for any error in a,
// so near gimbal lock (a, c individually ill-defined) the rotation stays exact.
Vec3 euler_from_quat(const Quat& q, const EulerOrder& order) {
  assert(valid_order(order));
  const int i = order.axes[0], j = order.axes[1], k = order.axes[2];
  const double s = order_parity(order);
  const auto& m = mat3d_from_quat(q).r;
  const double cos_b = std::hypot(m[i][i], m[i][j]);
  const double b = std::atan2(s * m[i][k], cos_b);
  // At lock the split is arbitrary: put it all in c.
  const double a = cos_b > 1e-7 ? std::atan2(-s * m[j][k], m[k][k]) : 0.0;
  const double ca = std::cos(a), sa = std::sin(a);
  // Row j of Ri(a)^T R: Ri(a) e_j = cos a e_j + s sin a e_k.
  const double mji = ca * m[j][i] + s * sa * m[k][i];
  const double mjj = ca * m[j][j] + s * sa * m[k][j];
  const double c = std::atan2(s * mji, mjj);
  return Vec3(wrap_angle(a), static_cast<float>(b), wrap_angle(c));
}

Mat3 mat3_from_quat(const Quat& q) {
  const auto& r = mat3d_from_quat(q).r;
  Mat3 m;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) m[col][row] = static_cast<float>(r[row][col]);
  }
  return m;
}

Quat quat_from_mat3(const Mat3& m) {
  Mat3d md;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) md.r[row][col] = m[col][row];
  }
  return quat_from_mat3d(md);
}

Rot6 rot6_from_mat3(const Mat3& m) {
  return Rot6{m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2]};
}

Mat3 mat3_from_rot6(const Rot6& r) {
  glm::dvec3 a(r[0], r[1], r[2]);
  glm::dvec3 b(r[3], r[4], r[5]);
  // Degenerate input (a zero half, or parallel halves) is not a rotation; pick
  // a deterministic one rather than return NaN into a pose.
  const double na = glm::length(a);
  a = na > 1e-12 ? a / na : glm::dvec3(1, 0, 0);
  b -= glm::dot(a, b) * a;
  double nb = glm::length(b);
  if (nb <= 1e-12) {
    b = std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    b -= glm::dot(a, b) * a;
    nb = glm::length(b);
  }
  b /= nb;
  const glm::dvec3 c = glm::cross(a, b);
  return Mat3(glm::vec3(a), glm::vec3(b), glm::vec3(c));  // columns
}

Rot6 rot6_from_quat(const Quat& q) { return rot6_from_mat3(mat3_from_quat(q)); }

Quat quat_from_rot6(const Rot6& r) { return quat_from_mat3(mat3_from_rot6(r)); }

Quat slerp(const Quat& a, const Quat& b_in, float t) {
  Quat b = b_in;
  double d = glm::dot(a, b);
  if (d < 0) b = -b, d = -d;  // shortest arc
  if (d > 0.9995) {
    // sin(theta) ~ 0: nlerp is accurate to well under 1e-6 here.
    return glm::normalize(a * (1.0f - t) + b * t);
  }
  const double theta = std::acos(std::min(d, 1.0));
  const double sin_theta = std::sin(theta);
  const float wa = static_cast<float>(std::sin((1.0 - t) * theta) / sin_theta);
  const float wb = static_cast<float>(std::sin(t * theta) / sin_theta);
  return glm::normalize(a * wa + b * wb);
}

float rotation_distance(const Quat& a, const Quat& b) {
  // atan2 of (|vector part|, |w|) of a^-1 b, not acos of the dot product:
  // acos loses all precision for small angles.
  const Quat d = glm::conjugate(a) * b;
  const double v = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
  return static_cast<float>(2.0 * std::atan2(v, std::abs(double(d.w))));
}

bool same_rotation(const Quat& a, const Quat& b, float tolerance_radians) {
  return rotation_distance(a, b) <= tolerance_radians;
}

Quat quat_from_yaw(float radians) { return quat_from_axis_angle(Vec3(0, 1, 0), radians); }

Quat shortest_arc(Vec3 a, Vec3 b) {
  const float la = glm::length(a), lb = glm::length(b);
  if (la < 1e-6f || lb < 1e-6f) return Quat(1, 0, 0, 0);
  a /= la, b /= lb;
  const float d = glm::dot(a, b);
  if (d < -0.999999f) {  // opposite: half a turn about any axis across a
    Vec3 axis = glm::cross(a, Vec3(1, 0, 0));
    if (glm::length(axis) < 1e-3f) axis = glm::cross(a, Vec3(0, 1, 0));
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  const Vec3 c = glm::cross(a, b);
  return glm::normalize(Quat(1.0f + d, c.x, c.y, c.z));
}

Quat quat_between(const Vec3& a, const Vec3& b) {
  const float d = glm::dot(a, b);
  if (d < -1.0f + 1e-6f) {
    const Vec3 axis = glm::cross(a, std::abs(a.x) < 0.9f ? Vec3(1, 0, 0) : Vec3(0, 1, 0));
    return quat_from_axis_angle(glm::normalize(axis), 3.14159265f);
  }
  const Vec3 c = glm::cross(a, b);
  return glm::normalize(Quat(1.0f + d, c.x, c.y, c.z));
}

}  // namespace mofa

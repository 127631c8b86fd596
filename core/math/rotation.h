// Rotations: the one place the project's conventions live.
//
// - Quaternions are glm::quat. Construct with glm::quat(w, x, y, z); GLM 0.9.9
//   stores them in memory as x, y, z, w. Files and tensors written by this
//   project always use the order (w, x, y, z). q and -q are the same rotation:
//   compare with rotation_distance / same_rotation, never component-wise.
// - Matrices are glm::mat3, column-major, acting on column vectors: v' = R v.
//   Composition R = A * B applies B first.
// - 6D: the first two columns of the matrix, (c0.x c0.y c0.z c1.x c1.y c1.z);
//   back to a matrix by Gram-Schmidt (c0 normalised, c1 orthogonalised, c2 =
//   c0 x c1), so any 6 numbers with independent halves give a rotation.
// - Euler: three angles in radians with an axis order as BVH lists channels:
//   order "ZXY" with angles (a, b, c) is R = Rz(a) * Rx(b) * Ry(c).
// - Units elsewhere: centimetres, Y up, right-handed; characters face +Z after
//   canonicalisation (see docs/representation.md).
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>

namespace mofa {

using Quat = glm::quat;
using Mat3 = glm::mat3;
using Vec3 = glm::vec3;
using Rot6 = std::array<float, 6>;

// Axis indices 0 = X, 1 = Y, 2 = Z; axes[0] is the leftmost (outermost) factor.
struct EulerOrder {
  std::array<int, 3> axes{2, 0, 1};  // ZXY, the BVH default
  std::string name() const;          // "ZXY"
};
// Parses "ZXY", "xyz", ...: three distinct axes. False for anything else.
bool parse_euler_order(const std::string& text, EulerOrder* out);

Quat quat_from_axis_angle(const Vec3& unit_axis, float radians);
Quat quat_from_euler(const Vec3& angles, const EulerOrder& order);
// Angles in (-pi, pi]; the middle angle in [-pi/2, pi/2]. At gimbal lock the
// split between the outer angles is arbitrary but the rotation is exact.
Vec3 euler_from_quat(const Quat& q, const EulerOrder& order);

Mat3 mat3_from_quat(const Quat& q);
Quat quat_from_mat3(const Mat3& m);  // m must be a rotation; result has w >= 0

Rot6 rot6_from_mat3(const Mat3& m);
Mat3 mat3_from_rot6(const Rot6& r);  // Gram-Schmidt
Rot6 rot6_from_quat(const Quat& q);
Quat quat_from_rot6(const Rot6& r);

// Shortest-arc spherical interpolation, t in [0, 1]; handles q and -q.
Quat slerp(const Quat& a, const Quat& b, float t);
// Angle in radians of a^-1 b, in [0, pi]; 0 for q and -q.
float rotation_distance(const Quat& a, const Quat& b);
bool same_rotation(const Quat& a, const Quat& b, float tolerance_radians = 1e-5f);

// Rotation about +Y by `radians` (heading): maps +Z towards +X for radians > 0.
Quat quat_from_yaw(float radians);

// The rotation taking direction a onto direction b by the shortest arc
// (identity for a zero vector; half a turn for opposite directions).
Quat shortest_arc(Vec3 a, Vec3 b);

// Smallest rotation taking unit a onto unit b (half a turn about some axis
// normal to a when they are opposite).
Quat quat_between(const Vec3& a, const Vec3& b);

}  // namespace mofa

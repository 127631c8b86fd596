#include "skeleton/skeleton.h"

#include <array>
#include <cassert>
#include <vector>

namespace mofa {
namespace {

// FK needs the parents' global rotations even when the caller does not want
// them; skeletons up to this size use a stack buffer so FK allocates nothing.
constexpr int kMaxStackJoints = 512;

void set_why(std::string* why, const std::string& text) {
  if (why) *why = text;
}

}  // namespace

int Skeleton::find(const std::string& name) const {
  for (int j = 0; j < num_joints(); ++j) {
    if (names[j] == name) return j;
  }
  return -1;
}

bool Skeleton::valid(std::string* why) const {
  const size_t n = names.size();
  if (n == 0) {
    set_why(why, "skeleton has no joints");
    return false;
  }
  if (parents.size() != n || offsets.size() != n || end_sites.size() != n || has_end_site.size() != n) {
    set_why(why, "skeleton arrays differ in size: names " + std::to_string(n) + ", parents " +
                     std::to_string(parents.size()) + ", offsets " + std::to_string(offsets.size()) +
                     ", end_sites " + std::to_string(end_sites.size()) + ", has_end_site " +
                     std::to_string(has_end_site.size()));
    return false;
  }
  if (parents[0] != -1) {
    set_why(why, "joint 0 (" + names[0] + ") must be the root (parent -1)");
    return false;
  }
  // Depth-first (pre-order): each joint's parent is the previous joint or one
  // of its ancestors, so every subtree is a contiguous range. That is stricter
  // than parents[j] < j and what a BVH hierarchy gives.
  for (size_t j = 1; j < n; ++j) {
    const int p = parents[j];
    bool on_path = false;
    for (int a = static_cast<int>(j) - 1; a >= 0; a = parents[a]) {
      if (a == p) {
        on_path = true;
        break;
      }
    }
    if (!on_path) {
      set_why(why, "joint " + std::to_string(j) + " (" + names[j] + ") has parent " + std::to_string(p) +
                       ", not the previous joint or one of its ancestors "
                       "(joints must be in depth-first order)");
      return false;
    }
  }
  return true;
}

void forward_kinematics(const Skeleton& skeleton, const Quat* local_rotations, const Vec3& root_translation,
                        Vec3* global_positions, Quat* global_rotations) {
  const int n = skeleton.num_joints();
  assert(static_cast<int>(skeleton.parents.size()) == n);
  assert(static_cast<int>(skeleton.offsets.size()) == n);
  assert(local_rotations != nullptr);
  if (n == 0) return;

  std::array<Quat, kMaxStackJoints> stack_rotations;
  std::vector<Quat> heap_rotations;
  Quat* rot = global_rotations;
  if (rot == nullptr) {
    if (n <= kMaxStackJoints) {
      rot = stack_rotations.data();
    } else {
      heap_rotations.resize(n);  // only for unusually large skeletons
      rot = heap_rotations.data();
    }
  }

  rot[0] = local_rotations[0];
  if (global_positions) global_positions[0] = root_translation;
  for (int j = 1; j < n; ++j) {
    const int p = skeleton.parents[j];
    assert(p >= 0 && p < j);
    rot[j] = rot[p] * local_rotations[j];
    if (global_positions) global_positions[j] = global_positions[p] + rot[p] * skeleton.offsets[j];
  }
}

bool same_joints(const Skeleton& a, const Skeleton& b, std::string* why) {
  if (a.num_joints() != b.num_joints()) {
    *why = std::to_string(a.num_joints()) + " joints, the model's skeleton has " +
           std::to_string(b.num_joints());
    return false;
  }
  for (int j = 0; j < a.num_joints(); ++j) {
    if (a.names[j] != b.names[j]) {
      *why = "joint " + std::to_string(j) + " is '" + a.names[j] + "', the model's skeleton has '" +
             b.names[j] + "'";
      return false;
    }
  }
  return true;
}

}  // namespace mofa

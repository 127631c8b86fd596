// Runtime skeleton: immutable after building, joints in depth-first order so
// that parents[j] < j and FK is one forward pass (as ozz's runtime Skeleton).
#pragma once

#include <string>
#include <vector>

#include "math/rotation.h"

namespace mofa {

struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;   // parents[0] == -1, parents[j] < j
  std::vector<Vec3> offsets;  // rest translation from the parent, cm
  // BVH "End Site" offsets: has_end_site[j] marks joints that carry one.
  std::vector<Vec3> end_sites;
  std::vector<unsigned char> has_end_site;

  int num_joints() const { return static_cast<int>(names.size()); }
  int find(const std::string& name) const;  // -1 when absent
  // True when the arrays agree in size and parents are depth-first.
  bool valid(std::string* why = nullptr) const;
};

// Global joint transforms from local rotations (J) and the root's translation.
// Root: position = root_translation, rotation = local[0]. Writes J entries to
// each non-null output. Allocates nothing.
void forward_kinematics(const Skeleton& skeleton, const Quat* local_rotations, const Vec3& root_translation,
                        Vec3* global_positions, Quat* global_rotations);

// A skeleton is usable for a model when its joints are the model's, by name
// and order (offsets may differ). False with *why naming the first mismatch.
bool same_joints(const Skeleton& a, const Skeleton& b, std::string* why);

}  // namespace mofa

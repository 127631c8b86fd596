// Left/right pairing of a skeleton's joints by name, for mirroring, heading
// and foot contacts. Names are matched, not positions: a pose tells nothing
// about which side is the character's left, a name does.
#pragma once

#include <string>
#include <vector>

#include "skeleton/skeleton.h"

namespace mofa {

enum class Side : unsigned char { kCentre, kLeft, kRight };

struct Symmetry {
  std::vector<int> partner;  // [joint]: the other side's joint, or the joint itself
  std::vector<Side> side;    // [joint]
  int num_pairs = 0;
};

// The side a name claims and the name of its partner, from the first rule
// that applies: "Left"/"Right" anywhere (also "left", "LEFT"); a suffix "_L",
// ".L", "-L", " L" (or lowercase); a prefix "L_", "L.", "L-" (or lowercase);
// a prefix "L" before an uppercase letter ("LHipJoint"); a suffix "L" after a
// lowercase letter ("HandL"). kCentre (and no partner name) when none does.
Side side_from_name(const std::string& name, std::string* partner_name);

// Pairs every joint whose name claims a side with the joint named as its
// partner; a claimed side whose partner is absent counts as centre. False
// with *error when nothing pairs, the root is not centre, or pairs disagree
// with the hierarchy (the partner of a joint's parent must be the parent of
// the joint's partner).
bool find_symmetry(const Skeleton& skeleton, Symmetry* out, std::string* error);

}  // namespace mofa

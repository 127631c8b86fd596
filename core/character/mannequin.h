// The default body: a smooth mannequin made for any humanoid skeleton from
// its bones (found by body part, as retargeting finds them). Each limb and
// torso piece is a tapered capsule; pieces meeting at a joint are blended
// smoothly, others only touch (no webbing under the arms); the surface is
// polygonised in a standing A-pose and skinned to the nearest bones.
#pragma once

#include <string>
#include <vector>

#include "character/character.h"

namespace mofa {

// Local rotations that stand the skeleton up in an A-pose facing +Z (its
// left towards +X): spine and neck up, arms out and 48 degrees down, legs
// down, feet forward. Joints of no body part keep their rest rotation.
std::vector<Quat> standing_pose(const Skeleton& skeleton);

// False with *error for a skeleton without hips, legs and arms (named).
bool make_mannequin(const Skeleton& skeleton, Character* out, std::string* error);

}  // namespace mofa

// Body parts from a skeleton's shape, for rigs whose joint names follow no
// scheme joint_map.cpp knows (Khronos' RiggedFigure: torso_joint_1,
// leg_joint_L_1, ...; a rig renamed to nonsense). No GL, no LibTorch.
#pragma once

#include <string>
#include <vector>

#include "retarget/joint_map.h"

namespace mofa {

// Fills the parts `parts` has no joint for with joints it leaves unclaimed
// (names go first). The hips are the joint where two legs and the spine
// meet, the spine being the branch that splits again into two arms and the
// neck (at the chest); legs and arms are the longest chains below, their
// two longest adjacent bones the upper and lower limb (lengths, so any pose
// will do); the head hangs below the neck. Left and right come from
// `standing`, each joint's position in a pose: up is hips to chest, forward
// the way the toes point (+Z, glTF's front, for a rig without toes), left
// up x forward. The spine between hips and chest is left to body_parts'
// chain. False when the pose cannot tell the sides apart (they are then
// guessed: the first branch is the left); *notes say what was found.
bool parts_from_topology(const Skeleton& skeleton, const std::vector<Vec3>& standing, std::vector<BodyPart>* parts,
                         std::vector<std::string>* notes);

}  // namespace mofa

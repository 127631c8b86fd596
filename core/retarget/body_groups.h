// The joints a partial key constrains: a body part as an animator names it
// (an arm, both arms, the upper body, the legs), found from the rig's body
// parts (joint_map.h), so any rig those match has them. No LibTorch.
#pragma once

#include <string>
#include <vector>

#include "skeleton/skeleton.h"

namespace mofa {

enum class BodyGroup { kLeftArm, kRightArm, kArms, kUpperBody, kLegs };
constexpr int kBodyGroups = 5;

const char* body_group_name(BodyGroup g);  // "left_arm", "right_arm", "arms", "upper_body", "legs"
bool parse_body_group(const std::string& name, BodyGroup* out);

// The group's joints, sorted: an arm is the shoulder down to the hand and
// whatever hangs below it (fingers); the upper body is the spine above the
// hips, neck, head and both arms; the legs both legs from the thigh down.
// A joint no part names belongs where its nearest named ancestor does. Empty
// when the rig has none of the group's parts.
std::vector<int> body_group_joints(const Skeleton& skeleton, BodyGroup group);

}  // namespace mofa

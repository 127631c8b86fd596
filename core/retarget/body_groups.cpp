#include "retarget/body_groups.h"

#include "retarget/joint_map.h"

namespace mofa {
namespace {

bool in_group(BodyPart p, BodyGroup g) {
  switch (p) {
    case BodyPart::kShoulderL:
    case BodyPart::kUpperArmL:
    case BodyPart::kLowerArmL:
    case BodyPart::kHandL:
      return g == BodyGroup::kLeftArm || g == BodyGroup::kArms || g == BodyGroup::kUpperBody;
    case BodyPart::kShoulderR:
    case BodyPart::kUpperArmR:
    case BodyPart::kLowerArmR:
    case BodyPart::kHandR:
      return g == BodyGroup::kRightArm || g == BodyGroup::kArms || g == BodyGroup::kUpperBody;
    case BodyPart::kSpine:
    case BodyPart::kChest:
    case BodyPart::kNeck:
    case BodyPart::kHead:
      return g == BodyGroup::kUpperBody;
    case BodyPart::kUpperLegL:
    case BodyPart::kLowerLegL:
    case BodyPart::kFootL:
    case BodyPart::kToesL:
    case BodyPart::kUpperLegR:
    case BodyPart::kLowerLegR:
    case BodyPart::kFootR:
    case BodyPart::kToesR:
      return g == BodyGroup::kLegs;
    case BodyPart::kNone:
    case BodyPart::kHips:
      return false;
  }
  return false;
}

constexpr const char* kNames[kBodyGroups] = {"left_arm", "right_arm", "arms", "upper_body", "legs"};

}  // namespace

const char* body_group_name(BodyGroup g) { return kNames[static_cast<int>(g)]; }

bool parse_body_group(const std::string& name, BodyGroup* out) {
  for (int i = 0; i < kBodyGroups; ++i) {
    if (name == kNames[i]) {
      *out = static_cast<BodyGroup>(i);
      return true;
    }
  }
  return false;
}

std::vector<int> body_group_joints(const Skeleton& skeleton, BodyGroup group) {
  std::vector<std::string> warnings;
  std::vector<BodyPart> parts = body_parts(skeleton, &warnings);
  // Unnamed joints take their parent's part (parents come first).
  for (int j = 1; j < skeleton.num_joints(); ++j)
    if (parts[j] == BodyPart::kNone) parts[j] = parts[skeleton.parents[j]];
  std::vector<int> out;
  for (int j = 0; j < skeleton.num_joints(); ++j)
    if (in_group(parts[j], group)) out.push_back(j);
  return out;
}

}  // namespace mofa

// Which joint of a source skeleton drives each joint of a target skeleton:
// found from names and topology (our rig's names, CMU, Mixamo, Rigify and
// Blender's .L/.R, Left*/Right*, l_/r_), or read from a small JSON file a
// user can edit. No GL, no LibTorch.
#pragma once

#include <string>
#include <vector>

#include "skeleton/skeleton.h"

namespace mofa {

// The body parts both rigs are matched on; a joint of neither kind (fingers,
// twist bones, extra spine joints) is left unmapped and keeps its rest pose.
enum class BodyPart {
  kNone, kHips, kSpine, kChest, kNeck, kHead,
  kShoulderL, kUpperArmL, kLowerArmL, kHandL, kUpperLegL, kLowerLegL, kFootL, kToesL,
  kShoulderR, kUpperArmR, kLowerArmR, kHandR, kUpperLegR, kLowerLegR, kFootR, kToesR,
};
const char* body_part_name(BodyPart p);

// Each joint's body part, from its name; the parts no name gives from the
// skeleton's shape (topology.h: the hips where the legs and spine meet, the
// limbs the chains below, left and right from the rest pose, or from
// `pose`, each joint's position in a standing frame, where the rest pose
// cannot tell them: a BVH's rest pose need not stand); and for the spine
// (whose joints every tool numbers differently) from the chain between the
// hips and the neck: spine is the first joint above the hips, chest the one
// the neck hangs from. *warnings names parts that two joints claim (the
// first in depth-first order wins) and the parts the shape gave.
// *sides_known: false when left and right had to be guessed.
std::vector<BodyPart> body_parts(const Skeleton& skeleton, std::vector<std::string>* warnings,
                                 const std::vector<Vec3>* pose = nullptr, bool* sides_known = nullptr);

// Each joint's position in the rest pose (identity rotations, the root at
// its offset).
std::vector<Vec3> rest_positions(const Skeleton& skeleton);

struct JointMap {
  std::vector<int> source_of;  // per target joint: the source joint that drives it, -1 none
};
int driven_joints(const JointMap& map);  // target joints a source joint drives

// Target joint t takes the source joint of the same body part (from names
// or shape; the poses as body_parts'). False with *error naming what could
// not be found: hips, spine and both legs in the target, or a part the
// target needs (hips, the legs' and arms' chains) in the source, or sides
// that could not be told; so a rig that could not be matched is refused
// rather than left frozen or retargeted into a heap. *warnings lists what
// was left out and what the shape gave.
bool auto_joint_map(const Skeleton& source, const Skeleton& target, JointMap* map,
                    std::vector<std::string>* warnings, std::string* error,
                    const std::vector<Vec3>* source_pose = nullptr, const std::vector<Vec3>* target_pose = nullptr);

// {"map": {"TargetJoint": "SourceJoint" or null, ...}}: every target joint
// named once; a name neither skeleton has is an error naming it and the file.
std::string joint_map_json(const Skeleton& source, const Skeleton& target, const JointMap& map);
bool read_joint_map(const std::string& path, const Skeleton& source, const Skeleton& target, JointMap* map,
                    std::string* error);
// The same from text (a project file's copy); *error without a file name.
bool parse_joint_map(const std::string& text, const Skeleton& source, const Skeleton& target, JointMap* map,
                     std::string* error);

}  // namespace mofa

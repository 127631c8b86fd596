// A clip on one skeleton played by another: each mapped joint's rotation is
// carried in world space, through the two rigs' rest poses, so a source in
// its rest pose puts every mapped bone of the target along the source's
// bone (a T-pose source drives an A-pose target into a T-pose), twisted as
// its body region says; an unmapped target joint between mapped ones spans
// them (along the source's bone between them), others keep their rest pose;
// the hips' height is scaled by the ratio of the two rigs' leg lengths (the
// feet stay on the ground), their path as RootPath says. No GL, no LibTorch.
#pragma once

#include <string>

#include "clip/clip.h"
#include "retarget/joint_map.h"

namespace mofa {

// Thigh plus shin, cm, the mean of the sides that have both (bone lengths:
// the same in every pose, and a rig's rest pose need not stand: Bandai-Namco's
// holds the legs out sideways); 0 for a skeleton without legs.
float leg_length(const Skeleton& skeleton);

// Where the target's hips go over the ground. kStride: along the source's
// path scaled by the leg lengths about the clip's first frame (longer legs,
// longer strides: the feet do not slide; it starts where the source does).
// kUnder: over the source's hips, frame for frame (a character drawn on the
// rig it is posed from, walking the path drawn for the rig).
enum class RootPath { kStride, kUnder };

// `source` (any skeleton) onto `target`, frame for frame at the source's
// rate; map.source_of has one entry per target joint. False with *error for
// a map of the wrong size or a source joint out of range.
//
// `source_standing` (local rotations, one per source joint), when given, is
// a pose in which the source stands, and the target's rest pose must stand
// too (a character's bind pose): the target's bones are laid against it
// rather than against the source's rest pose, which need not stand (ours
// holds every limb along the spine, so a limb's twist about its bone is
// left to the capture's conventions: a character's right leg and feet came
// out turned back to front), and the hips' height scales by the two
// standing hip heights (over the lowest joint) instead of the leg lengths.
bool retarget_clip(const Clip& source, const Skeleton& target, const JointMap& map, Clip* out,
                   std::string* error, RootPath root = RootPath::kStride,
                   const Quat* source_standing = nullptr);

// Each joint where the clip's first frame puts it: the pose that tells a
// rig's sides where its rest pose does not stand (auto_joint_map); empty
// for a clip without frames.
std::vector<Vec3> first_frame_positions(const Clip& clip);

// The map found from names (auto_joint_map), then retarget_clip: what
// every caller without a hand-written map wants. *driven: joints of the
// target that a source joint drives; source_standing as retarget_clip's.
bool retarget_by_names(const Clip& source, const Skeleton& target, Clip* out, int* driven,
                       std::vector<std::string>* warnings, std::string* error, RootPath root = RootPath::kStride,
                       const Quat* source_standing = nullptr);

}  // namespace mofa

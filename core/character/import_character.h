// Characters from files: a rigged, skinned model (FBX, glTF/GLB, COLLADA,
// read by assimp) or a BVH rig (its skeleton, the mannequin as its body).
// The result is in core's conventions whatever the file's: centimetres, Y
// up, a skeleton whose rest pose (identity rotations) is the mesh's bind
// pose with world-aligned offsets; the rig's own joint axes are kept in
// Character::joint_frames for writing motion back onto it.
#pragma once

#include <string>
#include <vector>

#include "character/character.h"
#include "clip/clip.h"

namespace mofa {

constexpr int kMaxCharacterJoints = 256;  // the viewport's skinning limit

// False with *error naming the file and what is wrong (unreadable, no
// skinned mesh, too many joints, weights out of range). *warnings: what was
// assumed (the unit, the up axis), dropped (unweighted vertices) or mended
// (weights that did not sum to 1, normalised so the mesh holds together).
bool load_character(const std::string& path, Character* out, std::vector<std::string>* warnings,
                    std::string* error);

// A clip from the same files: the first animation on the character's
// skeleton, sampled at its keys' rate (a BVH: as load_bvh_clip). False with
// *error naming the file when it has no skinned character or no animation.
bool load_character_clip(const std::string& path, Clip* out, std::vector<std::string>* warnings,
                         std::string* error);

}  // namespace mofa

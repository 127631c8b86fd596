// The skeleton `mofa retarget --to` and `mofa sample --rig` write onto.
#pragma once

#include <string>
#include <vector>

#include "character/character.h"
#include "clip/clip.h"

namespace mofa::cli {

// A BVH rig gives its skeleton alone (*has_body false: the exporter puts the
// mannequin on it when it can, so a rig that is not a humanoid still takes a
// --map); an FBX, glTF or COLLADA character gives itself, whose mesh and
// joint axes a glTF keeps. *first_frame (when given): a BVH rig's joints
// where its first frame puts them (its rest pose need not stand; this tells
// its sides), empty for a character. False with *error naming the file.
bool load_rig(const std::string& path, Character* out, bool* has_body, std::string* error,
              std::vector<Vec3>* first_frame = nullptr);

// What retarget_clip lays a character's bones against (its source_standing):
// our rig standing (assets/rigs/default.bvh's first frame, as the editor
// uses) when `source` is our rig and the target has a body (a character's
// bind pose stands); nullptr otherwise, or when that file cannot be read.
// `storage` keeps the pose alive.
const Quat* standing_pose(const Skeleton& source, bool has_body, Clip* storage);

}  // namespace mofa::cli

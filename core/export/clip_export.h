// Exporting a clip for other tools: glTF 2.0 (.glb binary or .gltf with an
// embedded buffer) or BVH, chosen by the file's extension. The one exporter
// behind `mofa sample --out`, `mofa export` and the editor's File > Export.
//
// glTF layout (metres, y up, as glTF wants; our clips are in cm):
//   nodes 0..J-1   the skeleton, one node per joint in the clip's order,
//                  translation = rest offset, rotation = identity (the BVH
//                  rest pose), or both in an imported rig's own axes; node 0
//                  is the scene root
//   node J         "Mannequin": the default body (character/mannequin.h)
//                  skinned to the joints, so the clip plays in any viewer;
//                  absent for a skeleton it cannot fit (not a humanoid)
//   skin 0         every joint, inverse bind matrices of the mannequin's
//                  standing bind pose
//   animation 0    root translation + every joint's rotation (x, y, z, w,
//                  unit), one key per frame at the clip's fps, LINEAR
#pragma once

#include <string>

#include "character/character.h"
#include "clip/clip.h"

namespace mofa {

// False with *error naming the file: unknown extension, an invalid clip,
// a write failure (written atomically: the old file survives). `character`:
// the glTF's body instead of the mannequin, the clip on its skeleton; its
// nodes then keep the rig's own axes (Character::joint_frames).
bool export_clip(const Clip& clip, const std::string& path, std::string* error,
                 const Character* character = nullptr);

// The glTF as bytes: binary (GLB) or JSON text with the buffer as a data URI.
bool gltf_bytes(const Clip& clip, const Character* character, bool binary, std::string* out, std::string* error);

}  // namespace mofa

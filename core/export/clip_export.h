// Exporting a clip for other tools: glTF 2.0 (.glb binary or .gltf with an
// embedded buffer) or BVH, chosen by the file's extension. The one exporter
// behind `mofa sample --out`, `mofa export` and the editor's File > Export.
//
// glTF layout (metres, y up, as glTF wants; our clips are in cm):
//   nodes 0..J-1   the skeleton, one node per joint in the clip's order,
//                  translation = rest offset, rotation = identity (the BVH
//                  rest pose is the bind pose); node 0 is the scene root
//   node J         "Body": a skinned mesh (one box per bone, each rigidly
//                  bound to the bone's parent joint) so the clip plays in
//                  any viewer
//   skin 0         every joint, inverse bind matrices of the rest pose
//   animation 0    root translation + every joint's rotation (x, y, z, w,
//                  unit), one key per frame at the clip's fps, LINEAR
#pragma once

#include <string>

#include "clip/clip.h"

namespace mofa {

// False with *error naming the file: unknown extension, an invalid clip,
// a write failure (written atomically: the old file survives).
bool export_clip(const Clip& clip, const std::string& path, std::string* error);

// The glTF as bytes: binary (GLB) or JSON text with the buffer as a data URI.
bool gltf_bytes(const Clip& clip, bool binary, std::string* out, std::string* error);

}  // namespace mofa

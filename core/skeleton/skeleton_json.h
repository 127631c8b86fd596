// A Skeleton as JSON, so a model file can carry the rig it was trained on
// (the model's features decode to a clip only with that skeleton). No
// LibTorch here.
//
//   {"joints": [{"name": "Hips", "parent": -1, "offset": [0, 93.3, 0]},
//               {"name": "Head", "parent": 3, "offset": [6.4, 0, 0], "end_site": [8, 0, 0]}, ...]}
//
// Joints in the skeleton's (depth-first) order; "parent" is an index into
// the same array, -1 for the root only; "end_site" is present exactly for
// joints that carry a BVH End Site. Offsets in cm. Floats are written with
// enough digits to read back bit for bit.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "skeleton/skeleton.h"

namespace mofa {

nlohmann::json skeleton_to_json(const Skeleton& skeleton);

// Checks every field and the result (Skeleton::valid); false with *error
// naming the field ("joints[3].offset: expected 3 numbers"), *out untouched.
bool skeleton_from_json(const nlohmann::json& j, Skeleton* out, std::string* error);

}  // namespace mofa

// The classic in-betweening baseline `mofa eval --baseline interp` compares
// against: no model, no training. Joint rotations SLERP between keyframes
// (held before the first and after the last); the root takes the request's
// path (x, z, and height and heading where given; keyframe roots where set),
// linearly interpolated between the frames that give it.
#pragma once

#include "clip/clip.h"
#include "model/generate_request.h"

namespace mofa {

// A clip of request.frames frames at 20 fps on `skeleton`; request must be
// valid for it (validate_generate_request). No keyframes: the rest pose.
Clip interpolate_request(const Skeleton& skeleton, const GenerateRequest& request);

}  // namespace mofa

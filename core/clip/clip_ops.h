// Whole-clip transforms. Each returns a new clip or edits in place; none
// changes the skeleton's topology.
#pragma once

#include <string>

#include "clip/clip.h"

namespace mofa {

// Resamples to `fps` (> 0) over the same duration: SLERP for rotations, LERP
// for the root. Frame 0 is kept; the last output frame is the last time
// <= the source's duration (give or take a thousandth of a frame, so rounded
// BVH frame times such as 0.0333333 s do not lose the last frame).
Clip resample(const Clip& clip, float fps);

// The pose at a fractional source frame (clamped to the clip): SLERP of the
// rotations and LERP of the root between the frames around it; exact on a
// frame. Writes num_joints() rotations. The clip must have frames.
void sample_pose(const Clip& clip, double frame, Quat* rotations, Vec3* root);

// Frame 0 on the ground (lowest joint of frame 0 at y = 0), root at the
// origin in x/z, facing +Z (heading as defined in docs/representation.md).
void canonicalize(Clip* clip);

// Left/right mirror (x -> -x) with left/right joints swapped by name
// (`_L`/`_R`, `Left`/`Right`, ...). False with *error when the skeleton has no
// left/right pairing or its rest pose is not mirror-symmetric.
bool mirror(Clip* clip, std::string* error);

}  // namespace mofa

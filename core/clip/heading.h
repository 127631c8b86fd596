// Heading: which way a character faces on the ground.
//
// A skeleton's joint frames need not line up with the world (Bandai-Namco's
// Hips has the spine along local +X), so "forward" cannot be a fixed local
// axis. Instead each skeleton has a rest "left" axis: the rest-pose offset
// from a right joint to its left partner, taking the pair nearest the root
// (the hips on most rigs; the shoulders where the legs hang off another
// joint), expressed in the frame of the centre joint the pair hangs off (the
// anchor: the root, or Hips under an uncollapsed static root). Per frame,
// with G the anchor's global rotation,
//   left = G * left_rest,  forward = left x up,  heading = atan2(forward.x, forward.z),
// so heading 0 faces +Z and quat_from_yaw(heading) turns +Z to forward.
// Only the left axis is used, so the pelvis bending forward (pitch) leaves
// the heading alone. Turning the root by a yaw adds that yaw to the heading.
#pragma once

#include <vector>

#include "clip/clip.h"

namespace mofa {

struct HeadingAxis {
  int anchor = 0;             // joint whose global rotation turns `left`
  Vec3 left = Vec3(1, 0, 0);  // unit, in the anchor's frame
};

// Falls back to the root and its +X (the left of a BVH T-pose facing +Z)
// when no left/right pair is found or all pairs coincide at rest.
HeadingAxis heading_axis(const Skeleton& skeleton);

// Heading in (-pi, pi] of one pose (J local rotations). 0 when the left axis
// is vertical (lying on the side: no heading to speak of).
float heading_of(const Skeleton& skeleton, const HeadingAxis& axis, const Quat* local_rotations);

// Per-frame heading of a clip, radians in (-pi, pi].
std::vector<float> clip_headings(const Clip& clip);

// An angle wrapped to (-pi, pi]; for differences pass a - b.
float wrap_angle(float radians);

}  // namespace mofa

// The pose the editor shows at a frame, from the document alone (no view,
// no window), so the viewport, the rings, K and the inspector agree and a
// test can ask for it.
#pragma once

#include <vector>

#include "document/document_data.h"

namespace mofa {

// The skeleton drawn: the display clip's, else the rig.
const Skeleton& shown_skeleton(const DocumentData& d);

// The key at `frame` (rounded) while paused, when the shown skeleton is the
// rig's: the viewport shows it, so posing edits what is seen. Not while
// playing: the pose would hold for the half frame either side of a key.
const Keyframe* posed_key(const DocumentData& d, float frame, bool playing);

// Where a key without a root stands at `frame`: on `path` (else the origin)
// at `rest`'s standing height, as the model will place it.
Vec3 standing_at(const Clip& rest, const std::vector<PathPoint>& path, int frame);

// The pose at `frame`: the posed key, else the display clip, else SLERP
// between keys (held outside them), else `rest`'s first frame.
struct ShownPose {
  std::vector<Quat> local, global;
  Vec3 root{0.0f};
  std::vector<Vec3> positions;  // FK of local and root on shown_skeleton
};
ShownPose shown_pose(const DocumentData& d, const Clip& rest, float frame, bool playing);

}  // namespace mofa

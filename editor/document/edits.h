// Document edits the authoring tools make, as pure functions from one
// DocumentData to the next (the caller applies the result as one undo step).
// Frames stay sorted and unique; every function returns false, leaving *d
// alone, when the edit is impossible (a frame outside the clip, a target
// frame already taken, nothing at the frame given).
#pragma once

#include <vector>

#include "document/document_data.h"

namespace mofa {

// Inserts, or replaces the key at k.frame.
bool set_key(DocumentData* d, Keyframe k);
bool delete_key(DocumentData* d, int frame);
bool move_key(DocumentData* d, int from, int to);

bool set_path_point(DocumentData* d, PathPoint p);  // inserts or replaces at p.frame
bool delete_path_point(DocumentData* d, int frame);
// Moves the point at `frame` on the ground (keeps its frame).
bool move_path_point(DocumentData* d, int frame, float x, float z);

// The root path the model gets: the control points' centripetal
// Catmull-Rom spline sampled at every frame from the first point to the
// last (a segment's timing is its frames), each with x and z; pinned
// heights and headings stay on their own frames. Fewer than two points:
// the points as they are.
std::vector<PathPoint> dense_path(const std::vector<PathPoint>& control);

}  // namespace mofa

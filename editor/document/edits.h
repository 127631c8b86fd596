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
// Replaces the path by the one `clip`'s root takes: a point every `every`
// document frames and at the last frame both cover, where the root is then
// (sampled at the document's rate). False for a clip with no frames.
bool path_from_clip(DocumentData* d, const Clip& clip, int every);
bool delete_path_point(DocumentData* d, int frame);
// Moves the point at `frame` on the ground (keeps its frame). A heading
// override keeps its angle to the path, so a strafe stays a strafe.
bool move_path_point(DocumentData* d, int frame, float x, float z);
// Moves the point at `from` to frame `to`, strictly between its neighbours'
// frames (the points' order is the path's order).
bool retime_path_point(DocumentData* d, int from, int to);
// Makes the segment from the point at `frame` to the next last `frames`
// frames (>= 1); every later point moves by the same amount. False when
// one would leave the clip or there is no next point.
bool set_segment_frames(DocumentData* d, int frame, int frames);
// Overrides the point's heading as `offset` radians from the path's own
// direction there (pi/2 strafes right, -pi/2 left, pi walks backwards);
// clear = false removes the override.
bool set_point_heading(DocumentData* d, int frame, bool override, float offset);

// The root path the model gets: the control points' centripetal
// Catmull-Rom spline sampled at every frame from the first point to the
// last (a segment's timing is its frames), each with x and z, facing along
// the spline (the heading of its tangent) except near a point with a
// heading override: the override's angle to the tangent blends in from the
// previous point and out to the next. Pinned heights stay on their frames.
// Fewer than two points: the points as they are.
std::vector<PathPoint> dense_path(const std::vector<PathPoint>& control);
// The spline's direction of travel at `frame` (radians, heading.h's
// convention); false where the path stands still or does not reach.
bool path_direction(const std::vector<PathPoint>& control, int frame, float* heading);
// Faster than a sprint: a segment of the path no body covers on foot.
constexpr float kSprintMetresPerSecond = 8.0f;
// Speed (m/s, straight line) from control point i to i + 1 at `fps`;
// [i] for i < size - 1, empty for fewer than two points.
std::vector<float> segment_speeds(const std::vector<PathPoint>& control, float fps);

// Recomputes `locked` from `generated` (clip/foot_lock.h, contacts the
// model predicted, else clip/contacts.h's default rule) while
// settings.lock_feet, and clears it otherwise. False with *error when the clip has no legs to lock (`locked`
// is then cleared and the clip shows as it came).
bool relock(DocumentData* d, std::string* error);

// What the document sends the model: dense_path, or in waypoint mode
// (settings.path_mode) the points alone, each pinning only its own frame;
// with settings.stand_at_end, the last point's x and z on every frame after
// it to the clip's end.
std::vector<PathPoint> model_path(const DocumentData& d);

}  // namespace mofa

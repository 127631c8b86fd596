// Document edits the authoring tools make, as pure functions from one
// DocumentData to the next (the caller applies the result as one undo step).
// Frames stay sorted and unique; every function returns false, leaving *d
// alone, when the edit is impossible (a frame outside the clip, a target
// frame already taken, nothing at the frame given).
#pragma once

#include <vector>

#include "document/document_data.h"
#include "path/path_spline.h"  // dense_path, segment_speeds: what the tools draw

namespace mofa {

// Inserts, or replaces the key at k.frame.
bool set_key(DocumentData* d, Keyframe k);
bool delete_key(DocumentData* d, int frame);
bool move_key(DocumentData* d, int from, int to);

// New settings; a shorter clip drops the keys and path points past its end.
void set_settings(DocumentData* d, const DocumentSettings& s);

bool set_path_point(DocumentData* d, PathPoint p);  // inserts or replaces at p.frame
// Lengthens the clip so `frame` is in it (a clicked point past its end):
// false when that would pass the longest request (kMaxRequestFrames).
bool grow_to_fit(DocumentData* d, int frame);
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
// override = false removes the override.
bool set_point_heading(DocumentData* d, int frame, bool override, float offset);

// Recomputes `locked` from `generated` (clip/foot_lock.h, contacts the
// model predicted, else clip/contacts.h's default rule) while
// settings.lock_feet, and clears it otherwise. False with *error when the clip has no legs to lock (`locked`
// is then cleared and the clip shows as it came).
bool relock(DocumentData* d, std::string* error);

// What the document sends the model: request_path of its points with its
// settings (path_mode, stand_at_end, frames).
std::vector<PathPoint> model_path(const DocumentData& d);

}  // namespace mofa

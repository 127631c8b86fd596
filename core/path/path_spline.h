// The root path as an animator draws it: control points (clicks, or points
// taken from a clip's root) turned into the dense path the model is sent.
// One definition for the editor, `mofa eval --drawn-path` and training's
// drawn conditions, so all three see the same curve. No LibTorch, no GL.
#pragma once

#include <vector>

#include "clip/clip.h"
#include "model/generate_request.h"

namespace mofa {

// The control points' centripetal Catmull-Rom spline sampled at every frame
// from the first point to the last (a segment's timing is its frames, so
// each segment is evenly paced), each with x and z, facing along the spline
// (the heading of its tangent) except near a point with a heading override:
// the override's angle to the tangent blends in from the previous point and
// out to the next. Pinned heights stay on their frames. Fewer than two
// points: the points as they are.
std::vector<PathPoint> dense_path(const std::vector<PathPoint>& control);

// The spline's direction of travel at `frame` (radians, heading.h's
// convention); false where the path stands still or does not reach.
bool path_direction(const std::vector<PathPoint>& control, int frame, float* heading);

// Faster than a sprint: a segment of the path no body covers on foot.
constexpr float kSprintMetresPerSecond = 8.0f;
// Speed (m/s, straight line) from control point i to i + 1 at `fps`;
// [i] for i < size - 1, empty for fewer than two points.
std::vector<float> segment_speeds(const std::vector<PathPoint>& control, float fps);

// What a request is sent for `control` in a clip of `frames` frames: the
// dense path, or with `waypoints` the points alone, each pinning only its
// own frame; with `stand_at_end`, the last point's x, z and heading (where
// it has one) on every frame after it to the clip's end.
std::vector<PathPoint> request_path(const std::vector<PathPoint>& control, bool waypoints, bool stand_at_end,
                                    int frames);

// Control points on `clip`'s root path, as a person tracing it would click
// them: one every `every` frames at `fps` (the request's rate; the clip is
// sampled between its frames), and one at the last frame, up to `frames`
// frames. With `turn_heading_deg` > 0, a point whose captured heading is
// more than that many degrees from the spline's direction there gets the
// captured heading as an override (a strafe or a backwards walk, marked as
// the editor's inspector would). Empty for a clip with no frames.
std::vector<PathPoint> control_points_from_clip(const Clip& clip, float fps, int frames, int every,
                                                float turn_heading_deg = 0.0f);

}  // namespace mofa

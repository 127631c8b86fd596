// The editor's overlays: how well one clip meets the document's own
// constraints (its keys and drawn path) and how it moves, with per-frame
// curves for the timeline. The same functions as `mofa eval` (metrics.h).
#pragma once

#include <vector>

#include "clip/clip.h"
#include "model/generate_request.h"

namespace mofa {

struct ClipMetrics {
  int keys = 0;          // keys inside the clip
  double kmpjpe_cm = 0;  // mean joint error at the keys (in the key's root frame when it has no root)
  int path_points = 0;   // path points inside the clip
  double path_mean_cm = 0, path_max_cm = 0;  // root's ground distance from the path points
  double fs_cm = 0, js = 0, mf = 0;
  double stance = 0;  // share of frames a foot stands still on the floor (metrics.h stance_share)
  // [frame]: path deviation (cm, 0 where no point), foot slide (cm), acceleration (m/s^2),
  // stance (1 where a foot stands).
  std::vector<double> path_per_frame, slide_per_frame, accel_per_frame, stance_per_frame;
};

// Keys and path frames are in the clip's frames (20 fps for generated clips).
ClipMetrics measure_clip(const Clip& clip, const std::vector<Keyframe>& keys,
                         const std::vector<PathPoint>& path);

}  // namespace mofa

// Requests as an animator makes them in the editor, for judging motion the
// way the product meets it (`mofa eval-drawn`): a few clicked points on the
// ground turned into the request path by the editor's own code
// (path/path_spline.h), walking straight at three speeds, along a curve,
// round a right angle, zig-zag, a tight circle, strafing, backwards, a run,
// each ending in a stand. No LibTorch.
#pragma once

#include <string>
#include <vector>

#include "model/generate_request.h"

namespace mofa {

struct DrawnCase {
  std::string name;
  std::vector<PathPoint> control;  // the clicked points, frames at 20 fps
  int frames = 0;                  // the clip: the path, then standing at its end
  int moving = 0;                  // frames the path moves (the last point's frame)
  bool walk = true;                // a walk (false: a run)
};

// Every case, each 5 s of path and 2 s of standing (140 frames).
std::vector<DrawnCase> drawn_cases();

// The request the editor sends for a case (spline, stand at end, exact path).
GenerateRequest drawn_request(const DrawnCase& c);

}  // namespace mofa

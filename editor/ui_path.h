// The path tool's state (ui_tools.cpp drags and sketches in the viewport,
// ui_path.cpp edits the selected point in the inspector).
#pragma once

#include <vector>

#include "model/generate_request.h"

namespace mofa {

struct PathToolState {
  bool on = false;          // the viewport's left button draws the path
  int dragged_point = -1;   // frame of the path point being dragged, -1 none
  int selected_point = -1;  // frame of the path point the inspector edits, -1 none
  bool sketching = false;   // a left drag from empty ground is drawing the path
  std::vector<PathPoint> warned_path;  // the path warn_fast_path last looked at
};

}  // namespace mofa

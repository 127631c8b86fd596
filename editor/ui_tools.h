// The posing tools' state (ui_tools.cpp): the selected joint's rotate rings
// and the pose clipboard.
#pragma once

#include <glm/vec2.hpp>
#include <vector>

#include "math/rotation.h"

namespace mofa {

struct RotateRingsState {
  int hovered = -1, dragged = -1;  // ring axis under the mouse / being dragged
  float angle = 0.0f;              // radians the drag has turned so far
  glm::vec2 mouse{0.0f};           // the mouse at the drag's last step, viewport pixels
  Quat start{1, 0, 0, 0};          // the joint's local rotation when the drag began
};

struct PoseClipboard {
  std::vector<Quat> pose;  // empty: nothing copied
  Vec3 root{0.0f};
};

}  // namespace mofa

// The viewport's state (ui_viewport.cpp): camera, what is shown, where it
// was drawn, and the mannequin made for the shown skeleton.
#pragma once

#include <memory>

#include "character/character.h"
#include "viewport/camera.h"

namespace mofa {

struct ViewportState {
  OrbitCamera camera;
  bool show_grid = true, show_key_ghosts = true, show_body = true;
  bool follow = true;          // the camera follows the character over the ground
  Vec3 followed_root{0.0f};    // the root the follow camera last moved with
  int hovered_joint = -1;
  int x = 0, y = 0, w = 0, h = 0;  // in framebuffer pixels, set by the UI
  bool software_gl = false;        // llvmpipe and the like: antialiasing costs most of a frame
  // The mannequin for the skeleton shown (made again when it changes); null
  // for a skeleton it cannot fit (bones are drawn instead).
  std::shared_ptr<const Character> body;
  Skeleton body_skeleton;
};

}  // namespace mofa

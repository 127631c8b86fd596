// The capture walk the core tests retarget, skin and export
// (tests/data/editor/walk.bvh: a Bandai-Namco walk, CC BY-NC 4.0).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "bvh/bvh.h"
#include "clip/clip.h"

namespace mofa::test {

inline Clip capture_walk() {
  Clip c;
  std::string error;
  EXPECT_TRUE(load_bvh_clip(std::string(MOFA_TEST_DATA) + "/editor/walk.bvh", &c, &error)) << error;
  return c;
}

}  // namespace mofa::test

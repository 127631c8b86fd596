// Shared by the editor tests: the walk clip and documents built from it.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "bvh/bvh.h"
#include "clip/clip_ops.h"
#include "document/document_data.h"

namespace mofa::test {

inline std::string editor_data(const std::string& name) { return std::string(MOFA_TEST_DATA) + "/editor/" + name; }

inline std::shared_ptr<const Clip> walk_clip() {
  auto c = std::make_shared<Clip>();
  std::string error;
  EXPECT_TRUE(load_bvh_clip(editor_data("walk.bvh"), c.get(), &error)) << error;
  return c;
}

// Keys at model frames 0, 30, 60, 90 from walk.bvh frames 0, 15, 30, 45.
inline DocumentData keys_document() {
  const auto walk = walk_clip();
  DocumentData d;
  d.rig = std::make_shared<Skeleton>(walk->skeleton);
  for (int i = 0; i < 4; ++i) {
    Keyframe k;
    k.frame = 30 * i;
    k.local_rotations.assign(walk->frame_rotations(15 * i), walk->frame_rotations(15 * i) + walk->num_joints());
    k.root_position = walk->root_positions[15 * i];
    d.keys.push_back(k);
  }
  return d;
}

// walk.bvh as the reference, 40 frames, a path curving off the clip's own
// root line, and two keys.
inline DocumentData path_document() {
  DocumentData d = keys_document();
  d.keys.resize(2);
  d.keys[1].frame = 20;
  d.settings.frames = 40;
  d.settings.seed = 7;
  d.reference = walk_clip();
  d.reference_path = editor_data("walk.bvh");
  for (int f = 0; f < 40; f += 8) {
    const Vec3 r = d.reference->root_positions[std::min(59, f * 3 / 2)];
    PathPoint p;
    p.frame = f;
    p.x = r.x + 40.0f * std::sin(f / 10.0f);
    p.z = r.z;
    d.path.push_back(p);
  }
  PathPoint last = d.path.back();
  last.frame = 39;
  last.x += 20.0f;
  last.z += 40.0f;
  last.has_heading = true;
  last.heading = 0.5f;
  d.path.push_back(last);
  return d;
}

// A straight 3 m walk along +X over 60 frames, no keys: it strafes left
// at its middle point and walks backwards over the last segment (heading
// overrides), and asks for three candidates.
inline DocumentData strafe_document() {
  DocumentData d = keys_document();
  d.keys.clear();
  d.settings.frames = 60;
  d.settings.candidates = 3;
  d.settings.seed = 3;
  for (int i = 0; i < 5; ++i) {
    PathPoint p;
    p.frame = std::min(59, 15 * i);
    p.x = 75.0f * i;
    p.has_heading = i >= 2;
    p.heading = i == 2 ? 0.0f : -1.5707964f;  // +X is heading pi/2: 0 strafes left, -pi/2 backs up
    d.path.push_back(p);
  }
  return d;
}

// A 30 s walk (600 frames) around a figure of eight on a drawn path, a
// point every 3 s at 1.1 to 1.5 m/s, with one key pose (no root) at frame
// 300: what one model window (6 s) cannot cover.
inline DocumentData long_path_document() {
  DocumentData d = keys_document();
  d.keys.resize(1);
  d.keys[0].frame = 300;
  d.keys[0].has_root = false;
  d.settings.frames = 600;
  d.settings.seed = 11;
  const float xz[][2] = {{0, 0}, {0, 4}, {2, 7},   {5, 8},  {8, 7},   {9, 4},
                         {8, 1}, {5, 0}, {3, -2.5}, {3, -6}, {5, -8.5}, {8, -8}};
  for (int i = 0; i < 11; ++i) {
    PathPoint p;
    p.frame = std::min(599, 60 * i);
    p.x = 100.0f * xz[i][0];
    p.z = 100.0f * xz[i][1];
    d.path.push_back(p);
  }
  return d;
}

}  // namespace mofa::test

// The editable content of a project: what the animator authors (path,
// keyframes, settings) and the clips it works with. Plain values; clips
// are shared and immutable, so an undo snapshot costs a few vectors.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa {

// A root path control point on the ground at a frame (20 fps model frames).
struct PathPoint {
  int frame = 0;
  float x = 0.0f, z = 0.0f;  // cm
  bool has_heading = false;  // false: the heading follows the path tangent
  float heading = 0.0f;      // radians, 0 faces +z
  bool operator==(const PathPoint& o) const {
    return frame == o.frame && x == o.x && z == o.z && has_heading == o.has_heading && heading == o.heading;
  }
};

// A pose at a frame: one local rotation per rig joint, and the root.
struct Keyframe {
  int frame = 0;
  std::vector<Quat> rotations;
  Vec3 root{0.0f};
  bool operator==(const Keyframe& o) const {
    return frame == o.frame && rotations == o.rotations && root == o.root;
  }
};

struct DocumentSettings {
  int frames = 120;       // clip length, model frames
  float fps = 20.0f;      // the model's rate
  uint64_t seed = 1;
  std::string sampler = "dpmpp";  // dpmpp | ddim | ddpm
  int steps = 35;
  int candidates = 1;
  bool exact_keyframes = true;
  bool operator==(const DocumentSettings& o) const {
    return frames == o.frames && fps == o.fps && seed == o.seed && sampler == o.sampler && steps == o.steps &&
           candidates == o.candidates && exact_keyframes == o.exact_keyframes;
  }
};

struct DocumentData {
  std::shared_ptr<const Skeleton> rig;  // the skeleton keyframes refer to
  DocumentSettings settings;
  std::vector<PathPoint> path;  // sorted by frame, at most one per frame
  std::vector<Keyframe> keys;   // sorted by frame, at most one per frame
  std::string reference_path;   // the imported BVH, as given (absolute or relative to the project)
  std::shared_ptr<const Clip> reference;
  std::shared_ptr<const Clip> generated;

  // The clip the viewport plays: the generated one, else the reference.
  const Clip* display_clip() const { return generated ? generated.get() : reference.get(); }
  const Keyframe* key_at(int frame) const;
};

// Every rule the document keeps (frames in range and sorted, rotations per
// rig joint, finite numbers, known sampler). *error names the field, as
// "keys[2].rotations: 19 rotations, the rig has 21 joints".
bool validate_document(const DocumentData& data, std::string* error);

}  // namespace mofa

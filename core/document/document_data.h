// The editable content of a project: what the animator authors (path,
// keyframes, settings; the path points and keyframes are the generate
// request's own types) and the clips it works with. Plain values; clips
// are shared and immutable, so an undo snapshot costs a few vectors.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "character/character.h"
#include "clip/clip.h"
#include "model/generate_request.h"  // PathPoint, Keyframe: the document holds what a request needs
#include "retarget/joint_map.h"

namespace mofa {

struct DocumentSettings {
  int frames = 120;   // clip length, model frames
  float fps = 20.0f;  // the model's rate
  uint64_t seed = 1;
  std::string sampler = "dpmpp";  // dpmpp | ddim | ddpm
  int steps = 35;
  int candidates = 1;
  bool exact_keyframes = true;
  bool exact_path = true;
  // "spline": the path is the spline through the points, every frame;
  // "waypoints": only the points' own frames are constrained.
  std::string path_mode = "spline";
  // After the path's last point the character stands there (its x and z
  // held to the clip's end) instead of moving freely: a path clicked in a
  // few points otherwise ends early and the body wanders off.
  bool stand_at_end = true;
  // Show and export the generated clip foot-skate cleaned (DocumentData::locked).
  // On for a new document: on the editor's requests it lifts stance 0.28-0.79
  // -> 0.68-0.99 on forward walks and plants both feet where the path stops
  // (docs/results.md D); a project that says false keeps it off.
  bool lock_feet = true;
  bool operator==(const DocumentSettings& o) const {
    return frames == o.frames && fps == o.fps && seed == o.seed && sampler == o.sampler && steps == o.steps &&
           candidates == o.candidates && exact_keyframes == o.exact_keyframes && exact_path == o.exact_path &&
           path_mode == o.path_mode && stand_at_end == o.stand_at_end && lock_feet == o.lock_feet;
  }
};

struct DocumentData {
  std::shared_ptr<const Skeleton> rig;  // the skeleton keyframes refer to
  DocumentSettings settings;
  std::vector<PathPoint> path;  // sorted by frame, at most one per frame
  std::vector<Keyframe> keys;   // sorted by frame, at most one per frame
  std::string reference_path;   // the imported BVH, as given (absolute or relative to the project)
  std::shared_ptr<const Clip> reference;
  // File > Import Character: the user's character plays the display clip in
  // the viewport and File > Export writes onto it; character_map.source_of
  // names the rig joint driving each of its joints (-1: at rest).
  std::string character_path;
  std::shared_ptr<const Character> character;
  JointMap character_map;
  std::shared_ptr<const Clip> generated;  // the model's clip, as it came
  // The model's foot-contact probabilities for `generated` (frames x foot
  // joints, MotionGenerator::generate); empty when its model has no contact
  // head. Lock feet and the contact lanes use them.
  std::vector<float> generated_contacts;
  // `generated` with its feet locked (edits.h relock), derived, never saved.
  std::shared_ptr<const Clip> locked;

  // The clip the viewport plays and File > Export writes: the generated one
  // (locked while settings.lock_feet), else the reference.
  const Clip* display_clip() const {
    return generated ? (settings.lock_feet && locked ? locked.get() : generated.get()) : reference.get();
  }
  const Keyframe* key_at(int frame) const;
};

// Every rule the document keeps (frames in range and sorted, rotations per
// rig joint, finite numbers, known sampler). *error names the field, as
// "keys[2].rotations: 19 rotations, the rig has 21 joints".
bool validate_document(const DocumentData& data, std::string* error);

// A clip for the document's reference (a BVH, or the animation of a glTF,
// FBX or COLLADA character: character/import_character.h): a clip of another skeleton (CMU,
// Mixamo, ...) is retargeted onto `rig` (core/retarget), so its poses can
// be keys; *note says so ("its 31-joint skeleton retargeted onto the rig,
// 21 joints driven") or, when its joints match nothing, that it is shown as
// it is and cannot be keyed. False with *error when the file cannot be read.
bool load_reference_clip(const std::string& path, const Skeleton& rig, Clip* out, std::string* note,
                         std::string* error);

// A character for the document (core's load_character) and the joint map
// from the rig onto it by names. False with *error naming the file: not a
// character, or joints the names do not match (then a map must be given).
bool load_document_character(const std::string& path, const Skeleton& rig, Character* out, JointMap* map,
                             std::vector<std::string>* warnings, std::string* error);

// `clip` played by the document's character: through character_map for a
// clip on the rig, laid against `rig_standing` (the rig standing in its
// first frame: assets/rigs/default.bvh), by names for another skeleton; its
// hips over the rig's (RootPath::kUnder), so the character stays under the
// rig's joints. False with *error when there is no character or the clip's
// joints do not match.
bool clip_on_character(const DocumentData& d, const Clip& clip, const Clip& rig_standing, Clip* out,
                       std::string* error);

}  // namespace mofa

#include "document/document_data.h"

#include <cmath>
#include <utility>

#include "bvh/bvh.h"
#include "character/import_character.h"
#include "retarget/retarget.h"

namespace mofa {
namespace {

bool finite(float v) { return std::isfinite(v); }
bool finite(const Vec3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }
bool finite(const Quat& q) { return finite(q.w) && finite(q.x) && finite(q.y) && finite(q.z); }

bool fail(std::string* error, const std::string& m) {
  if (error) *error = m;
  return false;
}

}  // namespace

const Keyframe* DocumentData::key_at(int frame) const {
  for (const Keyframe& k : keys)
    if (k.frame == frame) return &k;
  return nullptr;
}

bool validate_document(const DocumentData& d, std::string* error) {
  const DocumentSettings& s = d.settings;
  if (s.frames < 1 || s.frames > kMaxRequestFrames)
    return fail(error, "settings.frames: " + std::to_string(s.frames) + " is not in 1.." +
                           std::to_string(kMaxRequestFrames) + " (2 minutes at 20 fps)");
  if (!(s.fps > 0 && s.fps <= 1000)) return fail(error, "settings.fps: must be in (0, 1000]");
  if (!known_sampler(s.sampler))
    return fail(error, "settings.sampler: '" + s.sampler + "' is not dpmpp, ddim or ddpm");
  if (s.path_mode != "spline" && s.path_mode != "waypoints")
    return fail(error, "settings.path_mode: '" + s.path_mode + "' is not spline or waypoints");
  if (s.steps < 1 || s.steps > kMaxSamplerSteps)
    return fail(error, "settings.steps: not in 1.." + std::to_string(kMaxSamplerSteps));
  if (s.candidates < 1 || s.candidates > kMaxCandidates)
    return fail(error, "settings.candidates: not in 1.." + std::to_string(kMaxCandidates));
  if (!d.rig) return fail(error, "rig: missing");
  std::string why;
  if (!d.rig->valid(&why)) return fail(error, "rig: " + why);
  for (size_t i = 0; i < d.path.size(); ++i) {
    const PathPoint& p = d.path[i];
    const std::string at = "path[" + std::to_string(i) + "]";
    if (p.frame < 0 || p.frame >= s.frames)
      return fail(error, at + ".frame: " + std::to_string(p.frame) + " is outside the clip");
    if (i > 0 && p.frame <= d.path[i - 1].frame)
      return fail(error, at + ".frame: not after the previous point's");
    if (!finite(p.x) || !finite(p.z) || !finite(p.y) || !finite(p.heading))
      return fail(error, at + ": not a finite number");
    if (const std::string far = path_point_too_far(p); !far.empty()) return fail(error, at + "." + far);
  }
  const int J = d.rig->num_joints();
  for (size_t i = 0; i < d.keys.size(); ++i) {
    const Keyframe& k = d.keys[i];
    const std::string at = "keys[" + std::to_string(i) + "]";
    if (k.frame < 0 || k.frame >= s.frames)
      return fail(error, at + ".frame: " + std::to_string(k.frame) + " is outside the clip");
    if (i > 0 && k.frame <= d.keys[i - 1].frame)
      return fail(error, at + ".frame: not after the previous key's");
    if (static_cast<int>(k.local_rotations.size()) != J)
      return fail(error, at + ".rotations: " + std::to_string(k.local_rotations.size()) +
                             " rotations, the rig has " + std::to_string(J) + " joints");
    for (const Quat& q : k.local_rotations)
      if (!finite(q)) return fail(error, at + ".rotations: not a finite number");
    if (!finite(k.root_position)) return fail(error, at + ".root: not a finite number");
    for (size_t n = 0; n < k.joints.size(); ++n) {
      if (k.joints[n] < 0 || k.joints[n] >= J || (n > 0 && k.joints[n] <= k.joints[n - 1]))
        return fail(error, at + ".joints: expected distinct joints of the rig in order");
    }
  }
  for (const auto* c : {d.reference.get(), d.generated.get()}) {
    if (c && !c->valid(&why))
      return fail(error, std::string(c == d.reference.get() ? "reference" : "generated") + ": " + why);
  }
  if (d.character) {
    const int n = d.character->skeleton.num_joints();
    if (static_cast<int>(d.character_map.source_of.size()) != n)
      return fail(error, "character_map: " + std::to_string(d.character_map.source_of.size()) +
                             " entries for a character of " + std::to_string(n) + " joints");
    for (int s : d.character_map.source_of)
      if (s >= J) return fail(error, "character_map: a rig joint out of range");
  }
  if (!d.generated_contacts.empty()) {
    const size_t frames = d.generated ? static_cast<size_t>(d.generated->num_frames) : 0;
    if (frames == 0 || d.generated_contacts.size() % frames != 0)
      return fail(error, "generated_contacts: " + std::to_string(d.generated_contacts.size()) +
                             " values for " + std::to_string(frames) + " generated frames");
    for (float p : d.generated_contacts)
      if (!(p >= 0.0f && p <= 1.0f)) return fail(error, "generated_contacts: a value outside [0, 1]");
  }
  return true;
}

bool load_document_character(const std::string& path, const Skeleton& rig, Character* out, JointMap* map,
                             std::vector<std::string>* warnings, std::string* error) {
  Character c;
  if (!load_character(path, &c, warnings, error)) return false;
  JointMap m;
  std::string why;
  if (!auto_joint_map(rig, c.skeleton, &m, warnings, &why)) return *error = path + ": " + why, false;
  *out = std::move(c);
  *map = std::move(m);
  return true;
}

bool clip_on_character(const DocumentData& d, const Clip& clip, const Clip& rig_standing, Clip* out,
                       std::string* error) {
  if (!d.character) return *error = "no character is imported", false;
  std::string why;
  // Under the rig, not on strides of its own: the viewport draws the rig's
  // joints on the character, and a drawn path is the rig's.
  if (d.rig && same_joints(clip.skeleton, *d.rig, &why)) {
    const bool stands = rig_standing.num_frames > 0 && same_joints(rig_standing.skeleton, *d.rig, &why);
    return retarget_clip(clip, d.character->skeleton, d.character_map, out, error, RootPath::kUnder,
                         stands ? rig_standing.frame_rotations(0) : nullptr);
  }
  return retarget_by_names(clip, d.character->skeleton, out, nullptr, nullptr, error, RootPath::kUnder);
}

bool load_reference_clip(const std::string& path, const Skeleton& rig, Clip* out, std::string* note,
                         std::string* error) {
  Clip clip;
  std::vector<std::string> assumed;  // a glTF's unit and up axis: its pose speaks for them
  if (!load_character_clip(path, &clip, &assumed, error)) return false;
  note->clear();
  std::string why;
  if (!same_joints(clip.skeleton, rig, &why)) {
    Clip on_rig;
    int driven = 0;
    std::vector<std::string> warnings;
    std::string unmatched;
    if (retarget_by_names(clip, rig, &on_rig, &driven, &warnings, &unmatched)) {
      *note = "its " + std::to_string(clip.num_joints()) + "-joint skeleton retargeted onto the rig (" +
              std::to_string(driven) + " of " + std::to_string(rig.num_joints()) + " joints driven)";
      clip = std::move(on_rig);
    } else {
      *note = "its skeleton is not the rig's and could not be matched (" + unmatched +
              "): shown as it is, its poses cannot be keys";
    }
  }
  *out = std::move(clip);
  return true;
}

}  // namespace mofa

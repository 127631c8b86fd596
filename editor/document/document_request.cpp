#include "document/document_request.h"

#include <algorithm>
#include <cmath>

#include "document/edits.h"

namespace mofa {

GenerateRequest request_from_document(const DocumentData& d) {
  GenerateRequest r;
  r.frames = d.settings.frames;
  r.keyframes = d.keys;
  r.path = model_path(d);  // what the viewport draws
  r.exact_keyframes = d.settings.exact_keyframes;
  r.exact_path = d.settings.exact_path;
  r.sampler = d.settings.sampler;
  r.steps = d.settings.steps;
  r.seed = d.settings.seed;
  r.candidates = d.settings.candidates;
  return r;
}

bool range_request(const DocumentData& d, int first, int last, GenerateRequest* out, std::string* error) {
  const Clip* c = d.generated.get();
  if (!c || c->num_frames != d.settings.frames || std::fabs(c->fps - d.settings.fps) > 1e-3f || !d.rig ||
      c->num_joints() != d.rig->num_joints()) {
    *error =
        "Regenerate range needs a generated clip of this document's length: generate the whole clip first";
    return false;
  }
  if (first < 0 || last >= c->num_frames || first > last) {
    *error = "Regenerate range: frames " + std::to_string(first) + "-" + std::to_string(last) +
             " are not inside the clip";
    return false;
  }
  if (first == 0 && last == c->num_frames - 1) {
    *error = "Regenerate range: the range is the whole clip (use Generate)";
    return false;
  }
  GenerateRequest r = request_from_document(d);
  r.keyframes.clear();
  for (int f = 0; f < c->num_frames; ++f) {
    if (f < first || f > last) {
      r.keyframes.push_back(keyframe_from_clip(*c, f));
    } else if (const Keyframe* k = d.key_at(f)) {
      r.keyframes.push_back(*k);
    }
  }
  std::vector<PathPoint> inside;
  for (const PathPoint& p : r.path)
    if (p.frame >= first && p.frame <= last) inside.push_back(p);
  r.path = std::move(inside);
  r.exact_keyframes = true;  // the kept frames are the clip's
  *out = std::move(r);
  return true;
}

Clip splice_range(const Clip& old, const Clip& fresh, int first, int last) {
  Clip out = old;
  const size_t J = static_cast<size_t>(old.num_joints());
  for (int f = first; f <= last; ++f) {
    std::copy_n(fresh.frame_rotations(f), J, out.frame_rotations(f));
    out.root_positions[f] = fresh.root_positions[f];
  }
  return out;
}

std::vector<float> splice_range(const std::vector<float>& old, const std::vector<float>& fresh, int frames,
                                int first, int last) {
  if (old.empty() || old.size() != fresh.size() || frames <= 0 || old.size() % frames != 0) return {};
  const size_t F = old.size() / frames;
  std::vector<float> out = old;
  std::copy(fresh.begin() + first * F, fresh.begin() + (last + 1) * F, out.begin() + first * F);
  return out;
}

}  // namespace mofa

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

namespace {

bool same_settings(DocumentSettings a, DocumentSettings b) {
  a.lock_feet = b.lock_feet;  // shown, not generated
  return a == b;
}

}  // namespace

bool same_inputs(const DocumentData& a, const DocumentData& b) {
  return same_settings(a.settings, b.settings) && a.path == b.path && a.keys == b.keys;
}

bool changed_frames(const DocumentData& before, const DocumentData& after, int* first, int* last) {
  const int frames = after.settings.frames;
  if (!same_settings(before.settings, after.settings)) {
    *first = 0, *last = frames - 1;
    return frames > 0;
  }
  int lo = frames, hi = -1;
  auto mark = [&](int f) { lo = std::min(lo, f), hi = std::max(hi, f); };
  // Dense paths: a point moved changes the spline over its neighbours' segments.
  const std::vector<PathPoint> a = model_path(before), b = model_path(after);
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].frame < b[j].frame)) {
      mark(a[i++].frame);
    } else if (i == a.size() || b[j].frame < a[i].frame) {
      mark(b[j++].frame);
    } else {
      if (!(a[i] == b[j])) mark(a[i].frame);
      ++i, ++j;
    }
  }
  for (const Keyframe& k : before.keys) {
    const Keyframe* other = after.key_at(k.frame);
    if (!other || !(*other == k)) mark(k.frame);
  }
  for (const Keyframe& k : after.keys)
    if (!before.key_at(k.frame)) mark(k.frame);
  if (hi < 0) return false;
  *first = std::max(0, lo), *last = std::min(frames - 1, hi);
  return *first <= *last;
}

bool range_request(const DocumentData& d, int first, int last, GenerateRequest* out, int* offset,
                   std::string* error) {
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
  const int a = std::max(0, first - kRangeContext), b = std::min(c->num_frames - 1, last + kRangeContext);
  GenerateRequest r = request_from_document(d);
  r.frames = b - a + 1;
  r.keyframes.clear();
  for (int f = a; f <= b; ++f) {
    const Keyframe* key = d.key_at(f);
    if (f >= first && f <= last && !key) continue;
    r.keyframes.push_back(f < first || f > last ? keyframe_from_clip(*c, f) : *key);
    r.keyframes.back().frame = f - a;
  }
  std::vector<PathPoint> inside;
  for (PathPoint p : r.path)
    if (p.frame >= first && p.frame <= last) p.frame -= a, inside.push_back(p);
  r.path = std::move(inside);
  r.exact_keyframes = true;  // the kept frames are the clip's
  *out = std::move(r);
  *offset = a;
  return true;
}

Clip splice_range(const Clip& old, const Clip& fresh, int first, int last, int offset) {
  Clip out = old;
  const size_t J = static_cast<size_t>(old.num_joints());
  for (int f = first; f <= last; ++f) {
    std::copy_n(fresh.frame_rotations(f - offset), J, out.frame_rotations(f));
    out.root_positions[f] = fresh.root_positions[f - offset];
  }
  return out;
}

std::vector<float> splice_range(const std::vector<float>& old, const std::vector<float>& fresh, int frames,
                                int first, int last, int offset) {
  if (old.empty() || frames <= 0 || old.size() % frames != 0) return {};
  const size_t F = old.size() / frames;
  if (fresh.size() % F != 0 || fresh.size() / F < static_cast<size_t>(last - offset + 1)) return {};
  std::vector<float> out = old;
  std::copy(fresh.begin() + (first - offset) * F, fresh.begin() + (last - offset + 1) * F, out.begin() + first * F);
  return out;
}

}  // namespace mofa

#include "document/edits.h"

#include <algorithm>
#include <cmath>

#include "clip/heading.h"
#include "model/path_rests.h"
#include "path/path_spline.h"

namespace mofa {
namespace {

template <typename T>
typename std::vector<T>::iterator find_frame(std::vector<T>& v, int frame) {
  return std::find_if(v.begin(), v.end(), [&](const T& x) { return x.frame == frame; });
}

template <typename T>
void insert_sorted(std::vector<T>* v, T item) {
  auto it = std::lower_bound(v->begin(), v->end(), item.frame, [](const T& a, int f) { return a.frame < f; });
  if (it != v->end() && it->frame == item.frame) {
    *it = std::move(item);
  } else {
    v->insert(it, std::move(item));
  }
}

template <typename T>
bool erase_frame(std::vector<T>* v, int frame) {
  const auto it = find_frame(*v, frame);
  if (it == v->end()) return false;
  v->erase(it);
  return true;
}

bool in_clip(const DocumentData& d, int frame) { return frame >= 0 && frame < d.settings.frames; }

}  // namespace

bool set_key(DocumentData* d, Keyframe k) {
  if (!in_clip(*d, k.frame) || !d->rig || static_cast<int>(k.local_rotations.size()) != d->rig->num_joints())
    return false;
  insert_sorted(&d->keys, std::move(k));
  return true;
}

bool delete_key(DocumentData* d, int frame) { return erase_frame(&d->keys, frame); }

bool move_key(DocumentData* d, int from, int to) {
  const auto it = find_frame(d->keys, from);
  if (it == d->keys.end() || !in_clip(*d, to) || (to != from && find_frame(d->keys, to) != d->keys.end()))
    return false;
  Keyframe k = *it;
  d->keys.erase(it);
  k.frame = to;
  insert_sorted(&d->keys, std::move(k));
  return true;
}

void set_settings(DocumentData* d, const DocumentSettings& s) {
  d->settings = s;
  d->keys.erase(std::remove_if(d->keys.begin(), d->keys.end(), [&](const Keyframe& k) { return k.frame >= s.frames; }),
                d->keys.end());
  d->path.erase(
      std::remove_if(d->path.begin(), d->path.end(), [&](const PathPoint& p) { return p.frame >= s.frames; }),
      d->path.end());
}

bool grow_to_fit(DocumentData* d, int frame) {
  if (frame < 0 || frame >= kMaxRequestFrames) return false;
  d->settings.frames = std::max(d->settings.frames, frame + 1);
  return true;
}

bool set_path_point(DocumentData* d, PathPoint p) {
  if (!in_clip(*d, p.frame) || !std::isfinite(p.x) || !std::isfinite(p.z)) return false;
  insert_sorted(&d->path, p);
  return true;
}

bool path_from_clip(DocumentData* d, const Clip& clip, int every) {
  if (clip.num_frames < 1 || every < 1) return false;
  d->path = control_points_from_clip(clip, d->settings.fps, d->settings.frames, every);
  return true;
}

bool delete_path_point(DocumentData* d, int frame) { return erase_frame(&d->path, frame); }

bool move_path_point(DocumentData* d, int frame, float x, float z) {
  const auto it = find_frame(d->path, frame);
  if (it == d->path.end() || !std::isfinite(x) || !std::isfinite(z)) return false;
  float before = 0.0f, after = 0.0f;
  const bool turned = it->has_heading && path_direction(d->path, frame, &before);
  it->x = x;
  it->z = z;
  if (turned && path_direction(d->path, frame, &after))
    it->heading = wrap_angle(it->heading + after - before);
  return true;
}

bool retime_path_point(DocumentData* d, int from, int to) {
  const auto it = find_frame(d->path, from);
  if (it == d->path.end() || !in_clip(*d, to)) return false;
  if ((it != d->path.begin() && to <= std::prev(it)->frame) ||
      (std::next(it) != d->path.end() && to >= std::next(it)->frame))
    return false;
  it->frame = to;
  return true;
}

bool set_segment_frames(DocumentData* d, int frame, int frames) {
  const auto it = find_frame(d->path, frame);
  if (it == d->path.end() || std::next(it) == d->path.end() || frames < 1) return false;
  const int shift = frame + frames - std::next(it)->frame;
  if (!in_clip(*d, d->path.back().frame + shift)) return false;
  for (auto later = std::next(it); later != d->path.end(); ++later) later->frame += shift;
  return true;
}

bool set_point_heading(DocumentData* d, int frame, bool override, float offset) {
  const auto it = find_frame(d->path, frame);
  if (it == d->path.end() || !std::isfinite(offset)) return false;
  float along = 0.0f;  // where the path stands still the offset is the heading, as the inspector shows it
  if (override) path_direction(d->path, frame, &along);
  it->has_heading = override;
  it->heading = override ? wrap_angle(along + offset) : 0.0f;
  return true;
}

bool relock(DocumentData* d, std::string* error) {
  d->locked.reset();
  if (!d->settings.lock_feet || !d->generated) return true;
  Clip out;
  if (!lock_request_feet(*d->generated, d->generated_contacts, d->keys, model_path(*d), d->settings.exact_path, &out,
                         error))
    return false;
  d->locked = std::make_shared<const Clip>(std::move(out));
  return true;
}

std::vector<PathPoint> model_path(const DocumentData& d) {
  return request_path(d.path, d.settings.path_mode == "waypoints", d.settings.stand_at_end, d.settings.frames);
}

}  // namespace mofa

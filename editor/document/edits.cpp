#include "document/edits.h"

#include <algorithm>
#include <cmath>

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

// Centripetal Catmull-Rom (alpha 0.5) between p1 and p2 at t in [0, 1];
// p0 and p3 are the neighbours (ends duplicated). Barry-Goldman form.
glm::vec2 catmull_rom(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2, glm::vec2 p3, float t) {
  auto knot = [](float ti, glm::vec2 a, glm::vec2 b) {
    return ti + std::max(std::sqrt(glm::length(b - a)), 1e-3f);
  };
  const float t0 = 0.0f, t1 = knot(t0, p0, p1), t2 = knot(t1, p1, p2), t3 = knot(t2, p2, p3);
  const float u = t1 + (t2 - t1) * t;
  const glm::vec2 a1 = (t1 - u) / (t1 - t0) * p0 + (u - t0) / (t1 - t0) * p1;
  const glm::vec2 a2 = (t2 - u) / (t2 - t1) * p1 + (u - t1) / (t2 - t1) * p2;
  const glm::vec2 a3 = (t3 - u) / (t3 - t2) * p2 + (u - t2) / (t3 - t2) * p3;
  const glm::vec2 b1 = (t2 - u) / (t2 - t0) * a1 + (u - t0) / (t2 - t0) * a2;
  const glm::vec2 b2 = (t3 - u) / (t3 - t1) * a2 + (u - t1) / (t3 - t1) * a3;
  return (t2 - u) / (t2 - t1) * b1 + (u - t1) / (t2 - t1) * b2;
}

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

bool set_path_point(DocumentData* d, PathPoint p) {
  if (!in_clip(*d, p.frame) || !std::isfinite(p.x) || !std::isfinite(p.z)) return false;
  insert_sorted(&d->path, p);
  return true;
}

bool delete_path_point(DocumentData* d, int frame) { return erase_frame(&d->path, frame); }

bool move_path_point(DocumentData* d, int frame, float x, float z) {
  const auto it = find_frame(d->path, frame);
  if (it == d->path.end() || !std::isfinite(x) || !std::isfinite(z)) return false;
  it->x = x;
  it->z = z;
  return true;
}

std::vector<PathPoint> dense_path(const std::vector<PathPoint>& c) {
  if (c.size() < 2) return c;
  std::vector<PathPoint> out;
  const size_t n = c.size();
  auto xz = [&](size_t i) { return glm::vec2(c[i].x, c[i].z); };
  for (size_t i = 0; i + 1 < n; ++i) {
    const glm::vec2 p0 = xz(i > 0 ? i - 1 : i), p1 = xz(i), p2 = xz(i + 1),
                    p3 = xz(i + 2 < n ? i + 2 : i + 1);
    const int f0 = c[i].frame, f1 = c[i + 1].frame;
    for (int f = f0; f < f1; ++f) {
      PathPoint p;
      if (f == f0) {
        p = c[i];  // keeps its pinned height and heading
      } else {
        const glm::vec2 q = catmull_rom(p0, p1, p2, p3, static_cast<float>(f - f0) / (f1 - f0));
        p.frame = f;
        p.x = q.x;
        p.z = q.y;
      }
      out.push_back(p);
    }
  }
  out.push_back(c.back());
  return out;
}

}  // namespace mofa

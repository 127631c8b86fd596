#include "path/path_spline.h"

#include <algorithm>
#include <cmath>

#include "clip/heading.h"

namespace mofa {
namespace {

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

// The spline's x/z at every frame from the first point to the last; each
// control point's own frame keeps the point as it is.
std::vector<PathPoint> spline_points(const std::vector<PathPoint>& c) {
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
        p = c[i];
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

// Direction of travel per dense frame, by central differences; frames
// where the path stands still (under 0.25 cm a frame) keep the last moving
// frame's (before the first, the first's). Empty when it never moves.
std::vector<float> travel_headings(const std::vector<PathPoint>& dense) {
  const int n = static_cast<int>(dense.size());
  std::vector<float> h(n, 0.0f);
  std::vector<bool> moving(n, false);
  for (int i = 0; i < n; ++i) {
    const PathPoint &a = dense[std::max(i - 1, 0)], &b = dense[std::min(i + 1, n - 1)];
    const float dx = b.x - a.x, dz = b.z - a.z;
    if (std::hypot(dx, dz) < 0.25f * (b.frame - a.frame)) continue;
    h[i] = std::atan2(dx, dz);
    moving[i] = true;
  }
  const int first_moving = static_cast<int>(std::find(moving.begin(), moving.end(), true) - moving.begin());
  if (first_moving == n) return {};
  for (int i = 0; i < n; ++i)
    if (!moving[i]) h[i] = i < first_moving ? h[first_moving] : h[i - 1];
  return h;
}

}  // namespace

bool path_direction(const std::vector<PathPoint>& control, int frame, float* heading) {
  const std::vector<PathPoint> dense = spline_points(control);
  if (dense.size() < 2 || frame < dense.front().frame || frame > dense.back().frame) return false;
  const std::vector<float> h = travel_headings(dense);
  if (h.empty()) return false;
  *heading = h[frame - dense.front().frame];
  return true;
}

std::vector<PathPoint> dense_path(const std::vector<PathPoint>& c) {
  std::vector<PathPoint> out = spline_points(c);
  const std::vector<float> along = travel_headings(out);
  if (c.size() < 2 || along.empty()) return out;
  const int first = c.front().frame;
  // The override's angle to the direction of travel at each control point
  // (0 where none), blended linearly in time between neighbouring points.
  std::vector<float> offset(c.size(), 0.0f);
  for (size_t i = 0; i < c.size(); ++i)
    if (c[i].has_heading) offset[i] = wrap_angle(c[i].heading - along[c[i].frame - first]);
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    const int f0 = c[i].frame, f1 = c[i + 1].frame;
    for (int f = f0; f <= f1; ++f) {
      const float t = static_cast<float>(f - f0) / (f1 - f0);
      PathPoint& p = out[f - first];
      p.has_heading = true;
      p.heading = wrap_angle(along[f - first] + offset[i] + wrap_angle(offset[i + 1] - offset[i]) * t);
    }
  }
  return out;
}

std::vector<float> segment_speeds(const std::vector<PathPoint>& c, float fps) {
  std::vector<float> out;
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    const float cm = std::hypot(c[i + 1].x - c[i].x, c[i + 1].z - c[i].z);
    out.push_back(cm / 100.0f / (static_cast<float>(c[i + 1].frame - c[i].frame) / fps));
  }
  return out;
}

std::vector<PathPoint> request_path(const std::vector<PathPoint>& control, bool waypoints, bool stand_at_end,
                                    int frames) {
  std::vector<PathPoint> path = waypoints ? control : dense_path(control);
  if (stand_at_end && !path.empty()) {
    // Standing there facing where it arrived: x, z and the heading held,
    // so the body neither wanders nor turns on the spot.
    const PathPoint end = path.back();
    for (int f = end.frame + 1; f < frames; ++f) {
      PathPoint p{f, end.x, end.z};
      p.has_heading = end.has_heading;
      p.heading = end.heading;
      path.push_back(p);
    }
  }
  return path;
}

std::vector<PathPoint> control_points_from_clip(const Clip& clip, float fps, int frames, int every,
                                                float turn_heading_deg) {
  if (clip.num_frames < 1 || every < 1 || frames < 1) return {};
  const int last =
      std::min(frames - 1, static_cast<int>(std::floor((clip.num_frames - 1) / clip.fps * fps + 1e-4)));
  const std::vector<float> headings = clip_headings(clip);
  std::vector<PathPoint> path;
  std::vector<float> captured;  // the root's heading at each point
  for (int f = 0; f <= last; f = f == last ? last + 1 : std::min(f + every, last)) {
    const float at = f / fps * clip.fps;  // clip frames
    const int a = std::min(static_cast<int>(at), clip.num_frames - 1),
              b = std::min(a + 1, clip.num_frames - 1);
    const float w = at - static_cast<float>(a);
    const Vec3 root = glm::mix(clip.root_positions[a], clip.root_positions[b], w);
    PathPoint p;
    p.frame = f;
    p.x = root.x;
    p.z = root.z;
    path.push_back(p);
    captured.push_back(headings[a] + wrap_angle(headings[b] - headings[a]) * w);
  }
  if (turn_heading_deg > 0.0f) {
    const float limit = turn_heading_deg * 3.14159265f / 180.0f;
    std::vector<PathPoint> marked = path;
    for (size_t i = 0; i < path.size(); ++i) {
      float along = 0.0f;
      if (!path_direction(path, path[i].frame, &along)) continue;
      if (std::fabs(wrap_angle(captured[i] - along)) <= limit) continue;
      marked[i].has_heading = true;
      marked[i].heading = wrap_angle(captured[i]);
    }
    path = std::move(marked);
  }
  return path;
}

}  // namespace mofa

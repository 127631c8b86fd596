#include "eval/drawn_cases.h"

#include <cmath>

#include "path/path_spline.h"

namespace mofa {
namespace {

constexpr float kPi = 3.14159265f;
constexpr int kMoving = 100, kFrames = 140, kEvery = 20;  // a click a second

// Points every kEvery frames along pos(t), t in [0, 1] over the moving part.
template <class Pos>
std::vector<PathPoint> clicks(Pos pos, int every = kEvery) {
  std::vector<PathPoint> out;
  for (int f = 0; f <= kMoving; f += every) {
    PathPoint p;
    p.frame = f;
    const glm::vec2 q = pos(static_cast<float>(f) / kMoving);
    p.x = q.x;
    p.z = q.y;
    out.push_back(p);
  }
  return out;
}

DrawnCase make(std::string name, std::vector<PathPoint> control, bool walk = true) {
  DrawnCase c;
  c.name = std::move(name);
  c.control = std::move(control);
  c.frames = kFrames;
  c.moving = c.control.back().frame;
  c.walk = walk;
  return c;
}

// The same straight path with every point's heading overridden by `offset`
// from the direction of travel (+Z), as the inspector sets it.
std::vector<PathPoint> turned(std::vector<PathPoint> c, float offset) {
  for (PathPoint& p : c) p.has_heading = true, p.heading = offset;
  return c;
}

}  // namespace

std::vector<DrawnCase> drawn_cases() {
  const float seconds = kMoving / 20.0f;
  auto straight = [&](float mps) {
    return clicks([=](float t) { return glm::vec2(0.0f, 100.0f * mps * seconds * t); });
  };
  std::vector<DrawnCase> out;
  out.push_back(make("straight 0.6 m/s", straight(0.6f)));
  out.push_back(make("straight 1.0 m/s", straight(1.0f)));
  out.push_back(make("straight 1.5 m/s", straight(1.5f)));
  // A quarter circle of 4 m radius at 1.26 m/s.
  out.push_back(make("curve", clicks([](float t) {
                       const float a = 0.5f * kPi * t;
                       return glm::vec2(400.0f * (1.0f - std::cos(a)), 400.0f * std::sin(a));
                     })));
  // 3 m ahead, then 3 m to the right: a corner at frame 50.
  out.push_back(make("right angle", clicks([](float t) {
                       return t < 0.5f ? glm::vec2(0.0f, 600.0f * t)
                                       : glm::vec2(-600.0f * (t - 0.5f), 300.0f);
                     })));
  // Legs of 1.5 m at +-45 degrees, a turn every 1.25 s.
  {
    std::vector<PathPoint> c;
    for (int i = 0, f = 0; f <= kMoving; ++i, f += 25) {
      PathPoint p;
      p.frame = f;
      p.x = (i % 2 == 0) ? 0.0f : 106.0f;
      p.z = 106.0f * i;
      c.push_back(p);
    }
    out.push_back(make("zig-zag", c));
  }
  // Radius 1.2 m, once round in the 5 s (1.5 m/s), clicks every 0.5 s.
  out.push_back(make("tight circle", clicks(
                                         [](float t) {
                                           const float a = 2.0f * kPi * t;
                                           return glm::vec2(120.0f * (1.0f - std::cos(a)),
                                                            120.0f * std::sin(a));
                                         },
                                         10)));
  out.push_back(make("strafe right", turned(straight(0.8f), -0.5f * kPi)));
  out.push_back(make("backwards", turned(straight(0.8f), kPi)));
  out.push_back(make("run 3 m/s", straight(3.0f), false));
  return out;
}

GenerateRequest drawn_request(const DrawnCase& c) {
  GenerateRequest r;
  r.frames = c.frames;
  r.path = request_path(c.control, false, true, c.frames);
  r.exact_path = true;
  return r;
}

}  // namespace mofa

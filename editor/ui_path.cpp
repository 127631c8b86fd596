// Inspector > Path: spline or waypoint mode, and the selected control
// point's place, timing (frames or speed to the next point) and facing
// (along the path, strafing, backwards or a custom angle to it).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app.h"
#include "clip/heading.h"
#include "document/edits.h"
#include "document/merge_keys.h"

namespace mofa {
namespace {

constexpr float kPi = 3.14159265f;

// The facings the combo offers, as angles to the direction of travel.
const char* const kFacings[] = {"along the path", "strafe left", "strafe right", "backwards", "custom angle"};
const float kFacingOffsets[] = {0.0f, -kPi / 2, kPi / 2, kPi};

// Ground length of the spline between frames a and b (cm).
float spline_length(const std::vector<PathPoint>& dense, int a, int b) {
  float len = 0.0f;
  for (size_t i = 1; i < dense.size(); ++i)
    if (dense[i].frame > a && dense[i].frame <= b)
      len += std::hypot(dense[i].x - dense[i - 1].x, dense[i].z - dense[i - 1].z);
  return len;
}

}  // namespace

void App::warn_fast_path() {
  const std::vector<PathPoint>& path = doc_.data().path;
  if (path == path_tool_.warned_path) return;
  path_tool_.warned_path = path;
  const std::vector<float> speeds = segment_speeds(path, doc_.data().settings.fps);
  for (size_t i = 0; i < speeds.size(); ++i) {
    if (speeds[i] <= kSprintMetresPerSecond) continue;
    char msg[160];
    std::snprintf(msg, sizeof msg,
                  "Path: frames %d-%d ask for %.1f m/s, faster than a sprint (%.0f m/s); marked red",
                  path[i].frame, path[i + 1].frame, speeds[i], kSprintMetresPerSecond);
    return set_status(msg, true);
  }
}

void App::draw_path_inspector() {
  const DocumentData& d = doc_.data();
  const float fps = d.settings.fps;
  auto apply = [&](const char* label, DocumentData next, int field) {
    std::string error;
    if (!doc_.apply(label, std::move(next), merge_key(MergeKind::kPathField, field), &error)) set_status(error, true);
  };
  auto sealed = [&] {
    if (ImGui::IsItemDeactivatedAfterEdit()) doc_.seal();
  };
  int mode = d.settings.path_mode == "waypoints" ? 1 : 0;
  const bool spline_clicked = ImGui::RadioButton("spline", &mode, 0);
  ImGui::SameLine();
  if ((ImGui::RadioButton("waypoints only", &mode, 1) || spline_clicked) &&
      (mode == 1) != (d.settings.path_mode == "waypoints")) {
    DocumentData next = d;
    next.settings.path_mode = mode == 1 ? "waypoints" : "spline";
    apply("Path mode", std::move(next), 0);
    doc_.seal();
  }
  const std::vector<PathPoint> dense = dense_path(d.path);
  if (d.path.size() >= 2) {
    const int span = d.path.back().frame - d.path.front().frame;
    const float len = spline_length(dense, d.path.front().frame, d.path.back().frame);
    ImGui::TextWrapped("%zu points, %.2f m in %.2f s (%.2f m/s)", d.path.size(), len / 100.0f, span / fps,
                       len / 100.0f / std::max(span / fps, 1e-6f));
  }
  const auto it = std::find_if(d.path.begin(), d.path.end(),
                               [&](const PathPoint& p) { return p.frame == path_tool_.selected_point; });
  if (it == d.path.end()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("Click a path point (P in the viewport, or its dot on the timeline).");
    ImGui::PopTextWrapPos();
    return;
  }
  const PathPoint p = *it;
  ImGui::Text("point at frame %d", p.frame);
  float xz[2] = {p.x, p.z};
  if (ImGui::DragFloat2("x, z cm", xz, 0.5f, 0.0f, 0.0f, "%.1f")) {
    DocumentData next = d;
    if (move_path_point(&next, p.frame, xz[0], xz[1])) apply("Move path point", std::move(next), 1);
  }
  sealed();
  // Timing: the segment to the next point, in frames or as its speed; the
  // later points move with it.
  if (const auto nx = std::next(it); nx != d.path.end()) {
    int frames = nx->frame - p.frame;
    const float len = spline_length(dense, p.frame, nx->frame);
    float speed = len / 100.0f / (frames / fps);
    DocumentData next = d;
    if (ImGui::DragInt("frames to next", &frames, 0.2f, 1, d.settings.frames) &&
        set_segment_frames(&next, p.frame, frames))
      apply("Retime path", std::move(next), 2);
    sealed();
    next = d;
    if (ImGui::DragFloat("speed m/s", &speed, 0.01f, 0.05f, 20.0f, "%.2f") && speed > 0.0f &&
        set_segment_frames(&next, p.frame,
                           std::max(1, static_cast<int>(std::lround(len / 100.0f / speed * fps)))))
      apply("Retime path", std::move(next), 3);
    sealed();
  }
  // Facing: an override is kept as an angle to the direction of travel.
  float along = 0.0f;
  const bool has_direction = path_direction(d.path, p.frame, &along);
  const float offset = p.has_heading ? wrap_angle(p.heading - (has_direction ? along : 0.0f)) : 0.0f;
  int facing = 4;
  for (int i = 0; i < 4; ++i)
    if (std::fabs(wrap_angle(offset - kFacingOffsets[i])) < 1e-3f) facing = i;
  if (!p.has_heading) facing = 0;
  if (ImGui::Combo("facing", &facing, kFacings, 5)) {
    DocumentData next = d;
    const bool turned = facing != 0;
    if (set_point_heading(&next, p.frame, turned, facing < 4 ? kFacingOffsets[facing] : offset + kPi / 4))
      apply("Path point facing", std::move(next), 4);
    doc_.seal();
  }
  if (p.has_heading) {
    float deg = offset * 180.0f / kPi;
    if (ImGui::DragFloat("angle to path", &deg, 0.5f, -180.0f, 180.0f, "%.1f deg")) {
      DocumentData next = d;
      if (set_point_heading(&next, p.frame, true, deg * kPi / 180.0f))
        apply("Path point facing", std::move(next), 5);
    }
    sealed();
  }
  if (ImGui::Button("Delete point")) {
    DocumentData next = d;
    if (delete_path_point(&next, p.frame)) {
      apply("Delete path point", std::move(next), 6);
      doc_.seal();
    }
  }
}

}  // namespace mofa

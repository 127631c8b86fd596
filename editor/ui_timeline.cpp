// The timeline: transport buttons, a frame ruler with the playhead, key and
// path-point markers; click or drag on the ruler to scrub; the wheel zooms
// around the mouse, shift+wheel or a middle drag pans, and playback keeps
// the playhead in view.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app.h"
#include "document/edits.h"
#include "document/merge_keys.h"
#include "retarget/body_groups.h"
#include "ui_widgets.h"

namespace mofa {

bool set_playback_range(TimelineState* t, int start, int end, int last) {
  start = std::clamp(start, 0, last), end = std::clamp(end, 0, last);
  const bool swapped = start > end;
  if (swapped) std::swap(start, end);
  t->play_first = start;
  t->play_last = end >= last ? -1 : end;  // the end that follows the clip's length
  return swapped;
}

void App::draw_timeline(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Timeline", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  const int last = last_frame();
  if (ImGui::Button("|<")) playhead_ = 0.0f;
  ImGui::SameLine();
  if (ImGui::Button("<")) playhead_ = std::max(0.0f, std::floor(playhead_) - 1.0f);
  ImGui::SameLine();
  if (ImGui::Button(playing_ ? "Pause" : "Play", ImVec2(56, 0))) playing_ = !playing_;
  ImGui::SameLine();
  if (ImGui::Button(">")) playhead_ = std::min<float>(last, std::floor(playhead_) + 1.0f);
  ImGui::SameLine();
  if (ImGui::Button(">|")) playhead_ = static_cast<float>(last);
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &timeline_.loop);
  ImGui::SameLine();
  if (ImGui::Button("Key (K)")) add_key_at_playhead();
  ImGui::SameLine();

  if (ImGui::Button("Delete key (X)")) delete_key_at_playhead();
  ImGui::SameLine(0.0f, 24.0f);
  ImGui::Text("frame %3d / %d   %.2f s at %.0f fps", static_cast<int>(std::lround(playhead_)), last,
              playhead_ / doc_.data().settings.fps, doc_.data().settings.fps);
  // The playback range; Enter or leaving a field commits it.
  ImGui::SameLine(0.0f, 24.0f);
  ImGui::PushItemWidth(48.0f);
  int start = play_start(), end = play_end();
  bool changed = drag_int_on_commit("start", &start, 0.2f, 0, last);
  ImGui::SameLine();
  changed = drag_int_on_commit("end", &end, 0.2f, 0, last) || changed;
  if (changed && set_playback_range(&timeline_, start, end, last))
    set_status("Playback from " + std::to_string(play_start()) + " to " + std::to_string(play_end()) +
               ": the start was after the end, so they swapped");
  ImGui::PopItemWidth();
  // What K keys: the whole pose, or one body part (a partial key).
  ImGui::SameLine(0.0f, 24.0f);
  static const char* kParts[] = {"whole body", "left arm", "right arm", "arms", "upper body", "legs"};
  int part = timeline_.key_group + 1;
  ImGui::PushItemWidth(104.0f);
  if (ImGui::Combo("K keys", &part, kParts, 1 + kBodyGroups)) timeline_.key_group = part - 1;
  ImGui::PopItemWidth();

  // Ruler.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float left = p0.x + 8.0f, right = p0.x + avail.x - 8.0f;
  const float top = p0.y + 2.0f, bottom = p0.y + avail.y - 4.0f;
  const float whole = static_cast<float>(std::max(1, last));
  const float span = timeline_.view_span > 0.0f ? std::min(timeline_.view_span, whole) : whole;
  float first = std::clamp(timeline_.view_first, 0.0f, whole - span);
  if (playing_ && (playhead_ < first || playhead_ > first + span))
    first = std::clamp(playhead_ - 0.1f * span, 0.0f, whole - span);
  timeline_.view_first = first;
  auto fx = [&](float f) { return left + (right - left) * (f - first) / span; };
  dl->AddRectFilled(ImVec2(left, top), ImVec2(right, bottom), IM_COL32(36, 38, 42, 255), 3.0f);
  // Markers at the first and last frame reach 8 px past the ruler: keep them whole.
  dl->PushClipRect(ImVec2(left - 8.0f, top), ImVec2(right + 8.0f, bottom), true);
  // Labelled ticks at least 60 px apart, on round frame counts.
  const float px_per_frame = (right - left) / span;
  int step = 1;
  for (int s : {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000}) {
    step = s;
    if (s * px_per_frame >= 60.0f) break;
  }
  const int half = std::max(1, step / 2);
  for (int f = static_cast<int>(first) / half * half; f <= std::min<float>(last, first + span); f += half) {
    const bool major = f % step == 0;
    dl->AddLine(ImVec2(fx(f), top), ImVec2(fx(f), top + (major ? 12.0f : 6.0f)), IM_COL32(150, 150, 150, 255));
    if (major) {
      char label[16];
      std::snprintf(label, sizeof label, "%d", f);
      dl->AddText(ImVec2(fx(f) + 2.0f, top + 10.0f), IM_COL32(170, 170, 170, 255), label);
    }
  }
  // Labels at the top right, right to left. A clip at another rate (an
  // imported BVH): its own frame number and rate first.
  float label_right = right - 6.0f;
  auto top_label = [&](const char* text, ImU32 colour) {
    const ImVec2 size = ImGui::CalcTextSize(text);
    const ImVec2 a(label_right - size.x, top + 2.0f);
    dl->AddRectFilled(ImVec2(a.x - 3.0f, a.y), ImVec2(label_right + 3.0f, a.y + size.y), IM_COL32(36, 38, 42, 230), 2.0f);
    dl->AddText(a, colour, text);
    label_right = a.x - 14.0f;
  };
  if (const Clip* c = doc_.data().display_clip(); c && std::fabs(c->fps - doc_.data().settings.fps) > 1e-3f) {
    char own[96];
    const float t = playhead_ / doc_.data().settings.fps;
    std::snprintf(own, sizeof own, "clip frame %d / %d at %.0f fps",
                  std::min(c->num_frames - 1, static_cast<int>(std::lround(t * c->fps))), c->num_frames - 1, c->fps);
    top_label(own, IM_COL32(200, 200, 170, 255));
  }
  // The per-frame curve (O), behind the lanes: scaled to its own maximum,
  // which is written at the top right.
  const ClipMetrics* metrics = timeline_.plot != 0 ? overlays_.metrics(doc_.data()) : nullptr;
  if (metrics) {
    const std::vector<double>& v = timeline_.plot == 1   ? metrics->slide_per_frame
                                   : timeline_.plot == 2 ? metrics->path_per_frame
                                   : timeline_.plot == 3 ? metrics->accel_per_frame
                                                : metrics->stance_per_frame;
    const Clip* c = doc_.data().display_clip();
    double peak = 0.0;
    for (double x : v) peak = std::max(peak, x);
    const float scale = peak > 0 ? (bottom - top - 16.0f) / static_cast<float>(peak) : 0.0f;
    const ImU32 colour = timeline_.plot == 1   ? IM_COL32(240, 120, 60, 150)
                         : timeline_.plot == 2 ? IM_COL32(90, 170, 250, 150)
                         : timeline_.plot == 3 ? IM_COL32(200, 120, 240, 150)
                                      : IM_COL32(110, 210, 120, 150);
    for (size_t f = 0; f + 1 < v.size(); ++f) {
      const float a = fx(f / c->fps * doc_.data().settings.fps), b = fx((f + 1) / c->fps * doc_.data().settings.fps);
      dl->AddQuadFilled(ImVec2(a, bottom), ImVec2(a, bottom - scale * static_cast<float>(v[f])),
                        ImVec2(b, bottom - scale * static_cast<float>(v[f + 1])), ImVec2(b, bottom), colour);
    }
    char label[64];
    if (timeline_.plot == 4) {
      std::snprintf(label, sizeof label, "a foot standing, %.0f%% of frames", 100.0 * metrics->stance);
    } else {
      std::snprintf(label, sizeof label, "%s, max %.2f %s",
                    timeline_.plot == 1 ? "foot slide" : timeline_.plot == 2 ? "path deviation" : "acceleration", peak,
                    timeline_.plot == 3 ? "m/s^2" : "cm");
    }
    top_label(label, IM_COL32(220, 220, 220, 255));
  }
  // The range Regenerate range redoes, once there is a clip to keep.
  if (doc_.data().generated && job_.range_set && job_.range_first >= 0) {
    const ImVec2 a(fx(job_.range_first - 0.5f), top), b(fx(job_.range_last + 0.5f), bottom);
    dl->AddRectFilled(a, b, IM_COL32(120, 160, 255, 40));
    dl->AddRect(a, b, IM_COL32(120, 160, 255, 120));
  }
  // Lanes: keys (diamonds) and path points (dots), over their labels.
  const float key_y = top + 31.0f, path_y = top + 45.0f;
  dl->AddText(ImVec2(left + 4.0f, key_y - 7.0f), IM_COL32(140, 140, 140, 255), "keys");
  dl->AddText(ImVec2(left + 4.0f, path_y - 7.0f), IM_COL32(140, 140, 140, 255), "path");
  for (const Keyframe& k : doc_.data().keys) {
    const float kx = fx(k.frame);
    const ImVec2 n(kx, key_y - 7), e(kx + 7, key_y), so(kx, key_y + 7), w(kx - 7, key_y);
    if (k.joints.empty()) {
      dl->AddQuadFilled(n, e, so, w, IM_COL32(240, 190, 60, 255));
    } else {  // a partial key: an outline, the rest of the body free
      dl->AddQuadFilled(n, e, so, w, IM_COL32(36, 38, 42, 255));
      dl->AddQuad(n, e, so, w, IM_COL32(110, 220, 230, 255), 2.0f);
    }
  }
  for (const PathPoint& pp : doc_.data().path)
    dl->AddCircleFilled(ImVec2(fx(pp.frame), path_y), pp.frame == path_tool_.selected_point ? 5.0f : 3.5f,
                        pp.frame == path_tool_.selected_point ? IM_COL32(255, 255, 255, 255)
                        : pp.has_heading            ? IM_COL32(255, 150, 50, 255)
                                                    : IM_COL32(120, 200, 240, 255));
  // Contact lanes: where each foot is on the ground over the display clip.
  if (const FootContacts* fc = overlays_.contacts(doc_.data())) {
    const Clip* c = doc_.data().display_clip();
    const float lane_y = top + 55.0f;
    const char* names[2] = {"L foot", "R foot"};
    for (int side = 0; side < 2; ++side) {
      const std::vector<unsigned char>& on = side == 0 ? fc->left : fc->right;
      const float y0 = lane_y + side * 11.0f;
      dl->AddRectFilled(ImVec2(left, y0), ImVec2(right, y0 + 6.0f), IM_COL32(60, 40, 40, 160));
      for (int f = 0; f < fc->num_frames; ++f) {
        if (!on[f]) continue;
        const float a = std::max(fx(f / c->fps * doc_.data().settings.fps), left);
        const float b = std::min(fx((f + 1) / c->fps * doc_.data().settings.fps), right);
        if (a < b) dl->AddRectFilled(ImVec2(a, y0), ImVec2(b, y0 + 6.0f), IM_COL32(80, 200, 100, 220));
      }
      // The label over the bars (they run the whole width), on a backing.
      const ImVec2 size = ImGui::CalcTextSize(names[side]);
      dl->AddRectFilled(ImVec2(left + 2.0f, y0 - 4.0f), ImVec2(left + 6.0f + size.x, y0 + 9.0f),
                        IM_COL32(36, 38, 42, 200), 2.0f);
      dl->AddText(ImVec2(left + 4.0f, y0 - 5.0f), IM_COL32(160, 160, 160, 255), names[side]);
    }
  }
  // Outside the playback range: shaded.
  if (play_start() > 0) dl->AddRectFilled(ImVec2(fx(0), top), ImVec2(fx(play_start()), bottom), IM_COL32(0, 0, 0, 90));
  if (play_end() < last) dl->AddRectFilled(ImVec2(fx(play_end()), top), ImVec2(fx(last), bottom), IM_COL32(0, 0, 0, 90));
  // Playhead.
  const float px = fx(playhead_);
  dl->AddLine(ImVec2(px, top), ImVec2(px, bottom), IM_COL32(255, 80, 70, 255), 2.0f);
  dl->AddTriangleFilled(ImVec2(px - 6, top), ImVec2(px + 6, top), ImVec2(px, top + 8), IM_COL32(255, 80, 70, 255));
  // Zoomed in: where the view lies in the whole clip.
  if (span < whole) {
    const float a = left + (right - left) * first / whole, b = left + (right - left) * (first + span) / whole;
    dl->AddRectFilled(ImVec2(left, bottom - 4.0f), ImVec2(right, bottom), IM_COL32(60, 62, 68, 255));
    dl->AddRectFilled(ImVec2(a, bottom - 4.0f), ImVec2(std::max(b, a + 4.0f), bottom), IM_COL32(150, 155, 165, 255));
  }
  dl->PopClipRect();

  ImGui::SetCursorScreenPos(ImVec2(left, top));
  ImGui::InvisibleButton("##ruler", ImVec2(std::max(right - left, 1.0f), std::max(bottom - top, 1.0f)));
  const ImVec2 m = ImGui::GetIO().MousePos;
  const float mouse_frame = first + (m.x - left) / std::max(right - left, 1.0f) * span;
  const int frame_at_mouse = static_cast<int>(std::clamp(std::round(mouse_frame), 0.0f, static_cast<float>(last)));
  if (ImGui::IsItemHovered()) {
    const ImGuiIO& io = ImGui::GetIO();
    const float pan = io.KeyShift ? io.MouseWheel : io.MouseWheelH;
    if (!io.KeyShift && io.MouseWheel != 0.0f) {
      // Zoom about the frame under the mouse, from 10 frames to the whole clip.
      const float zoomed = std::clamp(span * std::pow(0.8f, io.MouseWheel), std::min(10.0f, whole), whole);
      timeline_.view_first = mouse_frame - (mouse_frame - first) * zoomed / span;
      timeline_.view_span = zoomed >= whole ? 0.0f : zoomed;
    }
    if (pan != 0.0f) timeline_.view_first = first - pan * 0.1f * span;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
      timeline_.view_first = first - io.MouseDelta.x / std::max(right - left, 1.0f) * span;
  }
  if (ImGui::IsItemActivated()) {
    // Pressed on a key diamond: drag the key; on a path dot: select the
    // point and retime it; with shift: mark the range to regenerate;
    // elsewhere: scrub.
    timeline_.dragged_key = timeline_.dragged_dot = -1;
    timeline_.range_anchor = ImGui::GetIO().KeyShift ? frame_at_mouse : -1;
    for (const Keyframe& k : doc_.data().keys)
      if (std::fabs(m.x - fx(k.frame)) < 8.0f && std::fabs(m.y - key_y) < 9.0f) timeline_.dragged_key = k.frame;
    for (const PathPoint& pp : doc_.data().path)
      if (std::fabs(m.x - fx(pp.frame)) < 6.0f && std::fabs(m.y - path_y) < 6.0f) timeline_.dragged_dot = path_tool_.selected_point = pp.frame;
    gesture_ = merge_key(MergeKind::kTimelineDrag, ImGui::GetFrameCount());
  }
  if (ImGui::IsItemActive()) {
    if (timeline_.range_anchor >= 0) {
      job_.range_first = std::min(timeline_.range_anchor, frame_at_mouse), job_.range_last = std::max(timeline_.range_anchor, frame_at_mouse);
      job_.range_set = true;
    } else if (timeline_.dragged_key >= 0) {
      DocumentData next = doc_.data();
      if (frame_at_mouse != timeline_.dragged_key && move_key(&next, timeline_.dragged_key, frame_at_mouse)) {
        edit("Move key", std::move(next), gesture_);
        timeline_.dragged_key = frame_at_mouse;
      }
    } else if (timeline_.dragged_dot >= 0) {
      DocumentData next = doc_.data();
      if (frame_at_mouse != timeline_.dragged_dot && retime_path_point(&next, timeline_.dragged_dot, frame_at_mouse)) {
        edit("Retime path point", std::move(next), gesture_);
        timeline_.dragged_dot = path_tool_.selected_point = frame_at_mouse;
      }
    }
    playhead_ = static_cast<float>(frame_at_mouse);
  }
  if (ImGui::IsItemDeactivated()) {
    timeline_.dragged_key = timeline_.dragged_dot = -1;
    doc_.seal();
  }
  ImGui::End();
}

}  // namespace mofa

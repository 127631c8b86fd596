// The inspector: generation settings, the selected joint, path, clip, metrics.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app.h"
#include "ui_widgets.h"
#include "document/edits.h"
#include "document/merge_keys.h"
#include "eval/metrics.h"

namespace mofa {

// One item is active at a time in ImGui, so one pending value serves all.
bool drag_int_on_commit(const char* label, int* value, float speed, int lo, int hi) {
  static ImGuiID active = 0;
  static int pending = 0;
  const ImGuiID id = ImGui::GetID(label);
  int v = active == id ? pending : *value;
  ImGui::DragInt(label, &v, speed, lo, hi);
  if (ImGui::IsItemActive()) {
    active = id, pending = v;
    return false;
  }
  if (active == id) active = 0;
  if (!ImGui::IsItemDeactivatedAfterEdit()) return false;
  *value = v;
  return true;
}


void App::draw_inspector(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Inspector", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PushItemWidth(-96.0f);  // room for the labels
  const DocumentData& d = doc_.data();
  if (ImGui::CollapsingHeader("Generation", ImGuiTreeNodeFlags_DefaultOpen)) {
    DocumentSettings s = d.settings;
    bool changed = false;
    int field = 0;
    auto edited = [&](bool c, int f) {
      if (c) changed = true, field = f;
      if (ImGui::IsItemDeactivatedAfterEdit()) doc_.seal();
    };
    edited(drag_int_on_commit("frames", &s.frames, 0.5f, 1, kMaxRequestFrames), 1);
    int seed = static_cast<int>(s.seed);
    edited(drag_int_on_commit("seed", &seed, 0.5f, 0, 1 << 30), 2);
    s.seed = static_cast<uint64_t>(std::max(0, seed));
    int si = 0;
    while (si + 1 < kSamplers && s.sampler != kSamplerNames[si]) ++si;
    edited(ImGui::Combo("sampler", &si, kSamplerNames, kSamplers), 3);
    s.sampler = kSamplerNames[si];
    edited(drag_int_on_commit("steps", &s.steps, 0.5f, 1, kMaxSamplerSteps), 4);
    edited(drag_int_on_commit("candidates", &s.candidates, 0.1f, 1, kMaxCandidates), 5);
    edited(ImGui::Checkbox("exact keyframes", &s.exact_keyframes), 6);
    edited(ImGui::Checkbox("exact path", &s.exact_path), 7);
    edited(ImGui::Checkbox("stand at path end", &s.stand_at_end), 8);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("After the last path point the character stays there");
    draw_generate_controls();
    if (changed && !(s == d.settings)) {
      DocumentData next = d;
      set_settings(&next, s);
      std::string error;
      if (!doc_.apply("Edit settings", std::move(next), merge_key(MergeKind::kSettingsField, field), &error))
        set_status(error, true);
    }
  }
  // Before the long sections (a selected path point, the metrics, a joint
  // map), so the rotation fields are in view beside the rings at 1280x720.
  if (ImGui::CollapsingHeader("Joint", ImGuiTreeNodeFlags_DefaultOpen)) {
    const Skeleton& sk = shown_skeleton();
    if (selected_joint_ < 0 || selected_joint_ >= sk.num_joints()) {
      ImGui::TextDisabled("Click a joint in the viewport.");
    } else {
      const ShownPose pose = shown_pose();
      const std::vector<Quat>& local = pose.local;
      const std::vector<Vec3>& p = pose.positions;
      const int j = selected_joint_;
      ImGui::Text("%s", sk.names[j].c_str());
      ImGui::Text("parent  %s", sk.parents[j] >= 0 ? sk.names[sk.parents[j]].c_str() : "(root)");
      ImGui::Text("world cm  %.1f  %.1f  %.1f", p[j].x, p[j].y, p[j].z);
      if (sk.num_joints() == doc_.data().rig->num_joints()) {
        // Posing: the joint's local rotation as Euler angles (degrees, ZXY
        // as in the corpus BVH), written into the key at the playhead as
        // the viewport's rings write it; a drag is one undo step.
        Vec3 e = glm::degrees(euler_from_quat(local[j], EulerOrder{}));
        if (ImGui::DragFloat3("rotation", &e.x, 0.5f, -180.0f, 180.0f, "%.1f"))
          pose_joint(j, quat_from_euler(glm::radians(e), EulerOrder{}), merge_key(MergeKind::kJointField, j));
        if (ImGui::IsItemDeactivatedAfterEdit()) doc_.seal();
        if (!posed_key()) ImGui::TextDisabled("an edit keys this frame");
      } else {
        const Vec3 e = glm::degrees(euler_from_quat(local[j], EulerOrder{}));
        ImGui::Text("local deg %.1f  %.1f  %.1f", e.x, e.y, e.z);
        ImGui::TextDisabled("this clip's skeleton is not the rig's: its poses cannot be keyed");
      }
    }
  }
  if (ImGui::CollapsingHeader("Path", ImGuiTreeNodeFlags_DefaultOpen)) draw_path_inspector();
  if (ImGui::CollapsingHeader("Clip", ImGuiTreeNodeFlags_DefaultOpen)) {
    const Clip* c = d.display_clip();
    if (!c) {
      ImGui::TextDisabled("No clip. File > Import Clip to add a reference.");
    } else {
      ImGui::Text("%s",
                  d.generated ? "generated" : std::filesystem::path(d.reference_path).filename().c_str());
      ImGui::TextWrapped("%d frames at %.0f fps, %.2f s, %d joints", c->num_frames, c->fps, c->duration_s(),
                         c->num_joints());
      if (ImGui::Button("Use its path")) {
        DocumentData e = d;
        std::string error;
        if (!path_from_clip(&e, *c, 10) || !doc_.apply("Path from clip", std::move(e), 0, &error))
          set_status(error.empty() ? "The clip has no path to take" : error, true);
        else
          set_status("The path is the clip's root path: a point every 10 frames");
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Replace the path by this clip's root path (a point every 10 frames)");
    }
    ImGui::Text("%zu keys, %zu path points", d.keys.size(), d.path.size());
    draw_metrics();
  }
  if (ImGui::CollapsingHeader("Character")) draw_character_inspector();
  ImGui::PopItemWidth();
  ImGui::End();
}

// The display clip's numbers, by the same code as `mofa eval` (docs/metrics.md).
void App::draw_metrics() {
  const ClipMetrics* m = overlays_.metrics(doc_.data());
  if (!m) return;
  ImGui::Separator();
  if (m->keys > 0) ImGui::Text("keys      K-MPJPE %.2f cm (%d)", m->kmpjpe_cm, m->keys);
  if (m->path_points > 0) ImGui::Text("path      mean %.1f, max %.1f cm", m->path_mean_cm, m->path_max_cm);
  ImGui::Text("feet      slide %.2f cm/frame, standing %.0f%%", m->fs_cm, 100.0 * m->stance);
  ImGui::Text("smooth    %.2f m/s^2", m->js);
  ImGui::Text("fluency   %.3f", m->mf);
  static const char* kPlots[] = {"off", "foot slide", "path deviation", "acceleration", "stance"};
  ImGui::Combo("curve (O)", &timeline_.plot, kPlots, 5);
  bool lock = doc_.data().settings.lock_feet;
  if (doc_.data().generated && ImGui::Checkbox("Lock feet (L)", &lock)) toggle_lock_feet();
}

void App::toggle_lock_feet() {
  DocumentData next = doc_.data();
  if (!next.generated) return set_status("Lock feet: no generated clip", true);
  next.settings.lock_feet = !next.settings.lock_feet;
  std::string error;
  if (!relock(&next, &error)) return set_status("Lock feet: " + error, true);
  if (!next.settings.lock_feet) {
    edit("Unlock feet", std::move(next));
    return set_status("Feet unlocked: the clip as the model made it");
  }
  const double before = foot_sliding_cm(Positions(*next.generated)),
               after = foot_sliding_cm(Positions(*next.locked));
  edit("Lock feet", std::move(next));
  char msg[128];
  std::snprintf(msg, sizeof msg, "Feet locked: foot sliding %.2f -> %.2f cm/frame", before, after);
  set_status(msg);
}

}  // namespace mofa

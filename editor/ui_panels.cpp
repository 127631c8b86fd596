// Menu bar, inspector, status bar, dialogs and keyboard shortcuts.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (ImGui's key indices are GLFW's on both platforms)
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app.h"
#include "app_actions.h"
#include "ui_widgets.h"
#include "document/edits.h"
#include "document/merge_keys.h"
#include "document/recovery.h"
#include "eval/metrics.h"
#include "export/clip_export.h"

namespace mofa {
namespace {


const char* const kShortcuts[][2] = {
    {"Ctrl+N", "New"},
    {"Ctrl+O", "Open"},
    {"Ctrl+S", "Save"},
    {"Ctrl+Shift+S", "Save As"},
    {"Ctrl+I", "Import a clip (BVH, glTF, FBX)"},
    {"Ctrl+Shift+I", "Import a character (FBX, glTF, COLLADA or a BVH rig)"},
    {"Ctrl+E", "Export (.glb, .gltf, .bvh)"},
    {"Ctrl+G", "Generate"},
    {"Ctrl+R", "Regenerate the range (shift+drag on the ruler), keep the rest"},
    {"Ctrl+Q", "Quit"},
    {"Ctrl+Z", "Undo"},
    {"Ctrl+Y, Ctrl+Shift+Z", "Redo"},
    {"Space", "Play / pause"},
    {"K", "Key the pose at the playhead"},
    {"X, Delete", "Delete the key at the playhead"},
    {"M", "Mirror the key at the playhead"},
    {"Ctrl+C / Ctrl+V", "Copy the pose / paste it as the key here"},
    {"P", "Path tool: click the ground to add points or drag to sketch; drag points, right-click deletes"},
    {"O", "Timeline curve: off, foot slide, path deviation, acceleration"},
    {"L", "Lock feet on/off: the generated clip's feet held while in contact (leg IK)"},
    {"Drag a key diamond", "Move the key in time"},
    {"Left / Right", "Previous / next frame"},
    {"Home / End", "First / last frame"},
    {"F", "Frame the selected joint, else the character"},
    {"B", "Body on or off (off: bones)"},
    {"Shift+F", "Frame the whole clip"},
    {"F12", "Save a screenshot (mofa-screenshot-N.png), even in a prompt"},
    {"Escape", "Close this window, Preferences, About or the file browser"},
    {"1 / 3 / 7", "Front / side / top view"},
    {"Left drag", "Orbit (click: select a joint)"},
    {"Shift+left, middle or right drag", "Pan"},
    {"Wheel", "Zoom"},
};

}  // namespace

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


void App::handle_shortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  // These work everywhere, a prompt or a text field open or not.
  if (pressed(GLFW_KEY_F12)) request_screenshot();
  if (pressed(GLFW_KEY_ESCAPE) && (dialogs_.show_shortcuts || dialogs_.show_prefs || dialogs_.show_about || files_.dialog)) {
    dialogs_.show_shortcuts = dialogs_.show_prefs = dialogs_.show_about = false;
    files_.dialog = kDialogNone;  // the browser closes on its next frame
    return;
  }
  // Nothing behind a dialog: typing a path must not key poses or turn the view.
  if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel) ||
      dialogs_.offer_recovery || dialogs_.pending_action != kActionNone || files_.dialog != kDialogNone)
    return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  if (ctrl) {
    if (pressed(GLFW_KEY_N)) request(kActionNew);
    if (pressed(GLFW_KEY_O)) request(kActionOpen);
    if (pressed(GLFW_KEY_S)) save(shift);
    if (pressed(GLFW_KEY_I))
      shift ? open_file_dialog(kDialogCharacter, doc_.data().character_path)
            : open_file_dialog(kDialogImport, doc_.data().reference_path);
    if (pressed(GLFW_KEY_Q)) request(kActionQuit);
    if (pressed(GLFW_KEY_E) && doc_.data().display_clip()) open_export_dialog();
    if (pressed(GLFW_KEY_G)) start_generate();
    if (pressed(GLFW_KEY_R)) start_regenerate_range();
    if (pressed(GLFW_KEY_C)) copy_pose();
    if (pressed(GLFW_KEY_V)) paste_pose();
    if (pressed(GLFW_KEY_Z)) undo(shift);
    if (pressed(GLFW_KEY_Y)) undo(true);
    return;
  }
  if (pressed(GLFW_KEY_SPACE)) playing_ = !playing_;
  if (pressed(GLFW_KEY_K)) add_key_at_playhead();
  if (pressed(GLFW_KEY_M)) mirror_key_at_playhead();
  if (pressed(GLFW_KEY_X) || pressed(GLFW_KEY_DELETE)) delete_key_at_playhead();
  if (pressed(GLFW_KEY_P)) path_tool_.on = !path_tool_.on;
  if (pressed(GLFW_KEY_B)) view_.show_body = !view_.show_body;
  if (pressed(GLFW_KEY_O)) timeline_.plot = (timeline_.plot + 1) % 5;
  if (pressed(GLFW_KEY_L) && doc_.data().generated) toggle_lock_feet();
  if (ImGui::IsKeyPressed(GLFW_KEY_LEFT))
    playhead_ = std::max(0.0f, std::floor(playhead_) - 1.0f), playing_ = false;
  if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) playhead_ = std::floor(playhead_) + 1.0f, playing_ = false;
  if (pressed(GLFW_KEY_HOME)) playhead_ = 0.0f;
  if (pressed(GLFW_KEY_END)) playhead_ = static_cast<float>(last_frame());
  if (pressed(GLFW_KEY_F)) shift ? frame_all() : frame_selected();
  if (pressed(GLFW_KEY_1)) view_.camera.set_view(OrbitCamera::View::kFront);
  if (pressed(GLFW_KEY_3)) view_.camera.set_view(OrbitCamera::View::kSide);
  if (pressed(GLFW_KEY_7)) view_.camera.set_view(OrbitCamera::View::kTop);
}

void App::undo(bool redo) {
  const std::string label = redo ? doc_.redo_label() : doc_.undo_label();
  if (redo ? !doc_.can_redo() : !doc_.can_undo())
    return set_status(redo ? "Nothing to redo" : "Nothing to undo");
  redo ? doc_.redo() : doc_.undo();
  set_status((redo ? "Redid: " : "Undid: ") + label);
}

void App::open_export_dialog() {
  // Beside the project, named after it.
  const std::filesystem::path project = doc_.path();
  open_file_dialog(kDialogExport,
                   (project.parent_path() / ((project.empty() ? "clip" : project.stem().string()) + ".glb")).string());
}

void App::export_to(const std::string& path) {
  const DocumentData& d = doc_.data();
  const Clip* c = d.display_clip();
  if (!c) return set_status("Nothing to export: no generated or reference clip", true);
  std::string error;
  if (d.character) {  // onto the user's character: its skeleton, axes and mesh
    Clip on_character;
    if (!clip_on_character(d, *c, &on_character, &error) ||
        !export_clip(on_character, path, &error, d.character.get()))
      return set_status(path + ": " + error, true);
    return set_status("Exported " + path + " onto " + d.character->name);
  }
  if (!export_clip(*c, path, &error)) return set_status(error, true);
  set_status("Exported " + path);
}

void App::request_screenshot() {
  do {  // the first free number: never overwrite an earlier screenshot
    screenshot_.request = "mofa-screenshot-" + std::to_string(++screenshot_.count) + ".png";
  } while (std::filesystem::exists(screenshot_.request));
}

void App::draw_menu() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New", "Ctrl+N")) request(kActionNew);
    if (ImGui::MenuItem("Open...", "Ctrl+O")) request(kActionOpen);
    if (ImGui::BeginMenu("Open Recent", !prefs_.recent.empty())) {
      for (const std::string& r : prefs_.recent) {
        if (ImGui::MenuItem(r.c_str())) {
          dialogs_.pending_path = r;
          request(kActionOpenPath);
        }
      }
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save", "Ctrl+S")) save(false);
    if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) save(true);
    ImGui::Separator();
    if (ImGui::MenuItem("Import Clip...", "Ctrl+I")) open_file_dialog(kDialogImport, doc_.data().reference_path);
    if (ImGui::MenuItem("Import Character...", "Ctrl+Shift+I"))
      open_file_dialog(kDialogCharacter, doc_.data().character_path);
    if (ImGui::MenuItem("Export...", "Ctrl+E", false, doc_.data().display_clip() != nullptr))
      open_export_dialog();
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) request(kActionQuit);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string u = "Undo " + doc_.undo_label(), r = "Redo " + doc_.redo_label();
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc_.can_undo())) undo(false);
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Y", false, doc_.can_redo())) undo(true);
    ImGui::Separator();
    if (ImGui::MenuItem("Preferences...")) dialogs_.show_prefs = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame Selected or Character", "F")) frame_selected();
    if (ImGui::MenuItem("Frame Clip", "Shift+F")) frame_all();
    if (ImGui::MenuItem("Front", "1")) view_.camera.set_view(OrbitCamera::View::kFront);
    if (ImGui::MenuItem("Side", "3")) view_.camera.set_view(OrbitCamera::View::kSide);
    if (ImGui::MenuItem("Top", "7")) view_.camera.set_view(OrbitCamera::View::kTop);
    ImGui::MenuItem("Ground Grid", nullptr, &view_.show_grid);
    ImGui::MenuItem("Body", "B", &view_.show_body);
    ImGui::MenuItem("Key Ghosts", nullptr, &view_.show_key_ghosts);
    if (bool f = view_.follow; ImGui::MenuItem("Follow Character", nullptr, &f)) set_follow(f);
    ImGui::Separator();
    if (ImGui::MenuItem("Save Screenshot", "F12")) request_screenshot();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keyboard Shortcuts")) dialogs_.show_shortcuts = true;
    if (ImGui::MenuItem("About MoFA Studio")) dialogs_.show_about = true;
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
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

void App::draw_status(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 3));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoSavedSettings);
  const std::string name =
      doc_.path().empty() ? "untitled" : std::filesystem::path(doc_.path()).filename().string();
  ImGui::Text("%s%s", name.c_str(), doc_.dirty() ? " *" : "");
  ImGui::SameLine(220.0f);
  if (status_.error) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", status_.text.c_str());
  } else {
    ImGui::TextUnformatted(status_.text.c_str());
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

void App::draw_dialogs() {
  if (dialogs_.pending_action != kActionNone) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("The document has unsaved changes.");
    const int action = dialogs_.pending_action;
    if (ImGui::Button("Save (Enter)") || ImGui::IsKeyPressed(GLFW_KEY_ENTER, false)) {
      if (!doc_.path().empty() && save_to(doc_.path()))
        run_action(action);
      else if (doc_.path().empty())
        save(true);
      dialogs_.pending_action = kActionNone;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
      dialogs_.pending_action = kActionNone;
      doc_.mark_saved();  // the user chose to drop them
      run_action(action);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) {
      dialogs_.pending_action = kActionNone;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }

  draw_file_browser();

  if (dialogs_.offer_recovery) ImGui::OpenPopup("Restore unsaved work?");
  if (ImGui::BeginPopupModal("Restore unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("The last session ended with unsaved changes (autosaved %s).", dialogs_.recovery_when.c_str());
    if (!dialogs_.recovery_original.empty()) ImGui::Text("They belong to %s.", dialogs_.recovery_original.c_str());
    // Enter restores: the choice that loses nothing.
    if (ImGui::Button("Restore (Enter)") || ImGui::IsKeyPressed(GLFW_KEY_ENTER, false)) {
      Recovery r;
      std::string error;
      if (read_recovery(&r, &error)) {
        doc_ = Document(std::move(r.data));
        doc_.set_path(r.original_path);
        // Restored work is unsaved until the user saves it; keep the recovery file until then.
        DocumentData same = doc_.data();
        doc_.apply("Restore", std::move(same));
        set_status("Restored the autosaved document; save it to keep it");
        reframe();
      } else {
        set_status(error, true);
      }
      dialogs_.offer_recovery = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
      discard_recovery();
      dialogs_.offer_recovery = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }

  if (dialogs_.show_shortcuts &&
      ImGui::Begin("Keyboard Shortcuts", &dialogs_.show_shortcuts, ImGuiWindowFlags_AlwaysAutoResize)) {
    if (ImGui::BeginTable("keys", 2)) {
      for (const auto& s : kShortcuts) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(s[0]);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(s[1]);
      }
      ImGui::EndTable();
    }
    ImGui::End();
  }
  if (dialogs_.show_prefs && ImGui::Begin("Preferences", &dialogs_.show_prefs, ImGuiWindowFlags_AlwaysAutoResize)) {
    auto persist = [&] {  // every change is saved at once
      std::string error;
      if (!save_prefs(prefs_, &error)) set_status(error, true);
    };
    if (ImGui::SliderInt("autosave every (s, 0 = off)", &prefs_.autosave_seconds, 0, 600)) persist();
    static const int kSamples[] = {-1, 0, 2, 4, 8};
    const char* names[] = {view_.software_gl ? "auto (off: software renderer)" : "auto (4x)", "off", "2x", "4x", "8x"};
    int si = 0;
    while (si < 4 && kSamples[si] != prefs_.msaa_samples) ++si;
    if (ImGui::Combo("viewport antialiasing", &si, names, 5)) {
      prefs_.msaa_samples = kSamples[si];
      scene_renderer_.set_samples(prefs_.resolved_msaa(view_.software_gl));
      persist();
    }
    if (ImGui::Checkbox("play when a generation arrives", &prefs_.play_after_generate)) persist();
    if (ImGui::Checkbox("time clicked path points at a walking pace", &prefs_.pace_clicked_points)) persist();
    ImGui::SliderFloat("orbit speed (degrees per pixel)", &prefs_.orbit_degrees_per_pixel, 0.05f, 1.0f, "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) persist();
    if (ImGui::Checkbox("the desktop's file dialogs (zenity, kdialog) when installed", &prefs_.native_file_dialogs)) persist();
    ImGui::Text("recovery file: %s", recovery_path().c_str());
    ImGui::End();
  }
  if (dialogs_.show_about && ImGui::Begin("About MoFA Studio", &dialogs_.show_about, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("MoFA Studio: keyframes and a path in, full-body motion out.");
    ImGui::Text("Model trained on the Bandai-Namco-Research-Motiondataset (CC BY-NC 4.0).");
    ImGui::End();
  }
}

}  // namespace mofa

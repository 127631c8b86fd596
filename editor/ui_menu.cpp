// The menu bar, keyboard shortcuts, undo and export.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (ImGui's key indices are GLFW's on both platforms)
#include <imgui.h>
#include <imgui_internal.h>  // GetTopMostPopupModal, ClosePopupsExceptModals (1.86)

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app.h"
#include "app_actions.h"
#include "export/clip_export.h"

namespace mofa {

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
  // An open menu or combo (a popup that is not a dialog): Escape closes it,
  // a Ctrl shortcut closes it and runs, other keys stay with it.
  const bool popup = ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
  const bool modal = ImGui::GetTopMostPopupModal() != nullptr;
  if (popup && !modal && pressed(GLFW_KEY_ESCAPE)) return ImGui::ClosePopupsExceptModals();
  // Nothing behind a dialog: typing a path must not key poses or turn the view.
  if (io.WantTextInput || modal || dialogs_.offer_recovery || dialogs_.pending_action != kActionNone ||
      files_.dialog != kDialogNone || (popup && !io.KeyCtrl))
    return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  if (ctrl) {
    if (popup) {  // only for a shortcut: Ctrl alone leaves the menu open
      static const int kShortcutKeys[] = {GLFW_KEY_N, GLFW_KEY_O, GLFW_KEY_S, GLFW_KEY_I, GLFW_KEY_Q, GLFW_KEY_E,
                                          GLFW_KEY_G, GLFW_KEY_R, GLFW_KEY_C, GLFW_KEY_V, GLFW_KEY_Z, GLFW_KEY_Y};
      if (std::none_of(std::begin(kShortcutKeys), std::end(kShortcutKeys), pressed)) return;
      ImGui::ClosePopupsExceptModals();
    }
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
  mark_inputs_seen();  // the state returned to shows its own clip: nothing to regenerate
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
    if (!clip_on_character(d, *c, *rest_, &on_character, &error) ||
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

}  // namespace mofa

// The status bar and the dialogs (save changes?, recovery, shortcuts, preferences, about).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (ImGui's key indices are GLFW's on both platforms)
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app.h"
#include "app_actions.h"
#include "document/recovery.h"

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
  if (ImGui::IsItemHovered() && !status_.text.empty()) {  // a message wider than the window, in full
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
    ImGui::TextUnformatted(status_.text.c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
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
      std::string error;
      if (restore_recovery(&error)) {
        set_status("Restored the autosaved document; save it to keep it");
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

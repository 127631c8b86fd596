// File dialogs: the desktop's own (file_dialog.h) when installed and
// allowed, else the editor's browser: a path field (what scripts and
// headless runs type into), the folder's folders and matching files, OK.
#include <imgui.h>

#include <cstdio>
#include <filesystem>

#include "app.h"
#include "app_actions.h"
#include "file_dialog.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

FileDialogRequest request_for(int dialog) {
  switch (dialog) {
    case kDialogOpen: return {false, "Open", "", "Projects and BVH clips", {".json", ".bvh"}};
    case kDialogSaveAs: return {true, "Save As", "", "Projects", {".json"}};
    case kDialogImport:
      return {false, "Import Clip", "", "Clips (BVH, or a character's animation)", {".bvh", ".glb", ".gltf", ".fbx", ".dae"}};
    case kDialogCharacter:
      return {false, "Import Character", "", "Characters", {".fbx", ".glb", ".gltf", ".dae", ".bvh"}};
    default: return {true, "Export", "", "glTF or BVH", {".glb", ".gltf", ".bvh"}};
  }
}

std::string folder_of(const std::string& path) {
  std::error_code ec;
  if (path.empty()) return fs::current_path(ec).string();
  if (fs::is_directory(path, ec)) return fs::absolute(path, ec).lexically_normal().string();
  const fs::path parent = fs::absolute(path, ec).parent_path();
  return fs::is_directory(parent, ec) ? parent.lexically_normal().string() : fs::current_path(ec).string();
}

}  // namespace

void App::open_file_dialog(int dialog, const std::string& start) {
  FileDialogRequest r = request_for(dialog);
  r.start = start.empty() ? folder_of("") : start;
  const std::string tool = headless_ || !prefs_.native_file_dialogs ? "" : NativeFileDialog::find_tool();
  if (!tool.empty()) {
    if (!files_.native) files_.native = std::make_unique<NativeFileDialog>();
    std::string error;
    if (files_.native->start(tool, r, &error)) {
      files_.native_kind = dialog;
      return set_status(r.title + ": choose the file in the dialog");
    }
    set_status(error + "; using the editor's file browser", true);
  }
  open_browser(dialog, start);
}

void App::open_browser(int dialog, const std::string& start) {
  files_.dialog = dialog;
  set_browse_text(start);
  files_.folder = folder_of(start);
  files_.listed.clear();
}

void App::poll_file_dialog() {
  if (!files_.native) return;
  std::string out;
  switch (files_.native->poll(&out)) {
    case NativeFileDialog::State::kChosen: return file_chosen(files_.native_kind, out);
    case NativeFileDialog::State::kCancelled: return set_status("");
    case NativeFileDialog::State::kFailed:  // the editor's own, then
      set_status("File dialog: " + out + "; using the editor's file browser", true);
      return open_browser(files_.native_kind, "");
    default: return;
  }
}

void App::file_chosen(int dialog, const std::string& path) {
  std::string error;
  switch (dialog) {
    case kDialogOpen:
      if (!open(path, &error)) set_status(error, true);
      break;
    case kDialogSaveAs: save_to(path); break;
    case kDialogImport: import_clip(path); break;
    case kDialogExport: export_to(path); break;
    case kDialogCharacter: import_character(path); break;
    default: break;
  }
}

void App::set_browse_text(const std::string& text) {
  std::snprintf(files_.path_buf, sizeof files_.path_buf, "%s", text.c_str());
  files_.pending_text = text;
}

void App::draw_file_browser() {
  if (files_.dialog != kDialogNone) ImGui::OpenPopup("File");
  ImGui::SetNextWindowSize(ImVec2(600, 0), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("File", nullptr, ImGuiWindowFlags_NoSavedSettings)) return;
  if (files_.dialog == kDialogNone) {  // Escape
    ImGui::CloseCurrentPopup();
    return ImGui::EndPopup();
  }
  const FileDialogRequest r = request_for(files_.dialog);
  std::string exts;
  for (const std::string& e : r.extensions) exts += (exts.empty() ? "" : ", ") + e;
  ImGui::Text("%s: pick a file below or type its path (%s)", r.title.c_str(), exts.c_str());
  if (ImGui::IsWindowAppearing() || files_.refocus) ImGui::SetKeyboardFocusHere();
  files_.refocus = false;
  ImGui::SetNextItemWidth(-1);
  // A path set while the field is being edited goes in through the callback:
  // an active field keeps its own copy of the text.
  auto replace = [](ImGuiInputTextCallbackData* d) {
    auto* pending = static_cast<std::string*>(d->UserData);
    if (!pending->empty()) {
      d->DeleteChars(0, d->BufTextLen);
      d->InsertChars(0, pending->c_str());
      pending->clear();
    }
    return 0;
  };
  bool accept = ImGui::InputText("##path", files_.path_buf, sizeof files_.path_buf,
                                 ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_CallbackAlways, replace,
                                 &files_.pending_text);

  // The folder's contents: a click on a folder goes in, on a file takes it,
  // a double click takes it and closes.
  if (files_.listed != files_.folder) {
    files_.listed = files_.folder;
    files_.error.clear();
    if (!list_folder(files_.folder, r.extensions, &files_.entries, &files_.error)) files_.entries.clear();
  }
  if (ImGui::Button("Up")) files_.folder = fs::path(files_.folder).parent_path().string();
  ImGui::SameLine();
  ImGui::TextUnformatted(files_.folder.c_str());
  ImGui::BeginChild("##entries", ImVec2(0, 260), true);
  if (!files_.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", files_.error.c_str());
  const std::string typed_name = fs::path(files_.path_buf).filename().string();
  std::string go_into;
  for (const DirEntry& e : files_.entries) {
    const std::string label = e.directory ? e.name + "/" : e.name;
    if (ImGui::Selectable(label.c_str(), !e.directory && e.name == typed_name, ImGuiSelectableFlags_AllowDoubleClick)) {
      const std::string full = (fs::path(files_.folder) / e.name).string();
      if (e.directory) {
        go_into = full;
      } else {
        set_browse_text(full);
        accept = accept || ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
      }
    }
  }
  if (files_.entries.empty() && files_.error.empty()) ImGui::TextDisabled("no folders or %s files here", exts.c_str());
  ImGui::EndChild();
  if (!go_into.empty()) {
    files_.folder = go_into;
    // A name typed for saving stays; it now goes into the new folder.
    const std::string keep = r.save ? (fs::path(go_into) / typed_name).string() : go_into + "/";
    set_browse_text(keep);
    files_.refocus = true;
  }

  std::error_code ec;
  const std::string p = files_.path_buf;
  const bool exists = !p.empty() && fs::is_regular_file(p, ec);
  if (ImGui::Button(r.save && exists ? "Replace" : "OK", ImVec2(90, 0))) accept = true;
  if (r.save && exists) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s exists", fs::path(p).filename().c_str());
  }
  ImGui::SameLine();
  const bool cancel = ImGui::Button("Cancel", ImVec2(90, 0));
  if (accept && !p.empty() && fs::is_directory(p, ec)) {
    files_.folder = folder_of(p);  // Enter on a folder opens it; typing goes on there
    set_browse_text(files_.folder + "/");
    accept = false;
    files_.refocus = true;
  }
  if ((accept && !p.empty()) || cancel) {
    const int dialog = files_.dialog;
    files_.dialog = kDialogNone;
    ImGui::CloseCurrentPopup();
    if (accept) file_chosen(dialog, p);
  }
  ImGui::EndPopup();
}

}  // namespace mofa

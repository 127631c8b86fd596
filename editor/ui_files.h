// The file dialogs' state (ui_files.cpp): the desktop's dialog while one is
// open, else the editor's own browser.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "file_dialog.h"

namespace mofa {

struct FileBrowserState {
  int dialog = 0;  // the browser is open for this (app_actions.h), waiting for a path
  char path_buf[1024] = {0};
  std::string folder, listed, error;  // the folder shown, and the one listed
  std::vector<DirEntry> entries;
  bool refocus = false;      // the path field takes the keyboard again next frame
  std::string pending_text;  // set_browse_text's text, for the field while it is active
  std::unique_ptr<NativeFileDialog> native;  // the desktop's dialog, while one is open
  int native_kind = 0;                       // what it is choosing for
};

}  // namespace mofa

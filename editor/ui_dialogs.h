// The dialogs' state (ui_dialogs.cpp): which are open and what they wait for.
#pragma once

#include <string>

namespace mofa {

struct DialogState {
  int pending_action = 0;    // waiting for "save changes?"
  std::string pending_path;  // the file a pending Open Recent opens
  bool show_shortcuts = false, show_prefs = false, show_about = false;
  bool offer_recovery = false;
  std::string recovery_when, recovery_original;
};

}  // namespace mofa

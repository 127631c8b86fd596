// Editor preferences that outlive a session: autosave interval and recent
// files, in $MOFA_STATE_DIR-style config: $XDG_CONFIG_HOME/mofa-studio/prefs.json.
#pragma once

#include <string>
#include <vector>

namespace mofa {

struct Prefs {
  int autosave_seconds = 30;  // 0 disables autosave
  // Viewport antialiasing: 0, 2, 4 or 8 samples, or -1 (auto): 4 on a GPU,
  // none on a software renderer, where 4x took a 1280x720 frame from 10.1 to
  // 18.7 ms (llvmpipe, 2 cores) and 2x to 17.0.
  int msaa_samples = -1;
  int resolved_msaa(bool software_renderer) const { return msaa_samples >= 0 ? msaa_samples : software_renderer ? 0 : 4; }
  bool play_after_generate = false;  // start playback when a generation arrives
  // A clicked path point after the last one comes as many frames later as a
  // walk (130 cm/s) takes to get there, as sketched points do; off: at the
  // playhead, which then moves on 10 frames.
  bool pace_clicked_points = true;
  // Orbit speed of a left drag in the viewport. Blender's turntable default
  // is 0.4; our viewport is smaller than Blender's usual one, so less.
  float orbit_degrees_per_pixel = 0.3f;
  // The file browser: the desktop's own (zenity or kdialog) when one is
  // installed, else the editor's; off: always the editor's.
  bool native_file_dialogs = true;
  std::vector<std::string> recent;   // most recent first, at most kMaxRecent
  static constexpr size_t kMaxRecent = 10;
  void add_recent(const std::string& path);
  // Where Save As puts a new document: beside the most recent file, else in
  // `home` ($HOME), not the folder the editor was started from (its own).
  std::string new_document_path(const char* home) const;
};

std::string prefs_path();
// A missing file gives the defaults; a broken one too, with *warning set.
Prefs load_prefs(std::string* warning);
bool save_prefs(const Prefs& prefs, std::string* error);

}  // namespace mofa

// Headless mode: the full UI rendered through OSMesa with no window system
// (screenshots, scripted input, frame-time benchmark).
#pragma once

#include <string>

namespace mofa {

struct HeadlessOptions {
  std::string open;        // project (.json) or clip (.bvh)
  std::string screenshot;  // PNG written after the frames (and script) ran
  std::string script;      // input events, see script.h
  int frame = 0;           // playhead
  int width = 1280, height = 720;
  int bench_frames = 0;    // > 0: play this many frames and print timing JSON
  int select_joint = -1;
  std::string model;       // default: the shipped model
  bool follow = false;     // camera follows the root
  int filmstrip = 0;       // > 0: the screenshot is this many viewport crops, frames spread over the clip
  int autosave_seconds = 0;  // > 0: autosave into the recovery file ($MOFA_STATE_DIR) every this many seconds of frames
  bool recover = false;      // offer the recovery file, as the window does at start-up
  bool live = false;         // live mode on (ui_generate.h GenerationJob::live)
  int bench_drag = 0;        // > 0: drag the middle path point this many real-time frames, print timing JSON
};

// Exit code: 0, or 1 with a message on stderr (unreadable file, no context).
int run_headless(const HeadlessOptions& options);

}  // namespace mofa

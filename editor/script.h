// Scripted input for headless runs, one event per line ('#' comments):
//   move X Y            mouse to pixel (X, Y), origin top left
//   down [left|right|middle] / up [...]   press / release a button (default left)
//   click X Y           move, press, run a frame, release
//   drag X0 Y0 X1 Y1 [shift]  press at the first point, move in 8 frames, release
//   wheel N             scroll N notches (> 0 zooms in)
//   key [ctrl+][shift+]NAME   press and release: a-z, 0-9, space, left, right,
//                       home, end, enter, escape, delete
//   type TEXT           the characters of TEXT (no spaces) into the focused field, one frame
//   frames N            run N frames with no input
//   screenshot FILE     write the current frame as PNG
// Every event runs at least one frame so ImGui sees it; a frame that starts
// the model (key ctrl+g) waits for it, so the next one shows the result.
#pragma once

#include <string>
#include <vector>

namespace mofa {

struct ScriptEvent {
  std::string op;
  std::vector<std::string> args;
  int line = 0;
};

// False with *error "FILE:LINE: message" for an unknown event or bad numbers.
bool read_script(const std::string& path, std::vector<ScriptEvent>* out, std::string* error);
// "ctrl+shift+z" -> GLFW key code and modifiers; false for an unknown key.
bool parse_script_key(const std::string& text, int* code, bool* ctrl, bool* shift);

}  // namespace mofa

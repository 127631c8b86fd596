// ImGui context set-up shared by the window and headless mode: no ini file
// (panels are laid out by the app; a stray imgui.ini would change pixels),
// our style, and the key map (GLFW key codes on both platforms).
#pragma once

namespace mofa {

void setup_imgui();

}  // namespace mofa

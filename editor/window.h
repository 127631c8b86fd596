// The interactive editor: a GLFW window with an OpenGL 3.3 core context.
#pragma once

#include <string>

namespace mofa {

// Exit code. Without a display it says why and how to run headless.
int run_window(const std::string& open_path, const std::string& model_path);

}  // namespace mofa

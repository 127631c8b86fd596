#include "imgui_setup.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

namespace mofa {

void setup_imgui() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  style.FrameRounding = 3.0f;
  style.WindowBorderSize = 1.0f;
  // ImGui 1.86 reads keys through io.KeyMap into io.KeysDown[native code];
  // the GLFW backend fills the same map, headless mode uses it directly.
  const int map[][2] = {{ImGuiKey_Tab, GLFW_KEY_TAB},       {ImGuiKey_LeftArrow, GLFW_KEY_LEFT},
                        {ImGuiKey_RightArrow, GLFW_KEY_RIGHT}, {ImGuiKey_UpArrow, GLFW_KEY_UP},
                        {ImGuiKey_DownArrow, GLFW_KEY_DOWN}, {ImGuiKey_PageUp, GLFW_KEY_PAGE_UP},
                        {ImGuiKey_PageDown, GLFW_KEY_PAGE_DOWN}, {ImGuiKey_Home, GLFW_KEY_HOME},
                        {ImGuiKey_End, GLFW_KEY_END},        {ImGuiKey_Insert, GLFW_KEY_INSERT},
                        {ImGuiKey_Delete, GLFW_KEY_DELETE},  {ImGuiKey_Backspace, GLFW_KEY_BACKSPACE},
                        {ImGuiKey_Space, GLFW_KEY_SPACE},    {ImGuiKey_Enter, GLFW_KEY_ENTER},
                        {ImGuiKey_Escape, GLFW_KEY_ESCAPE},  {ImGuiKey_KeyPadEnter, GLFW_KEY_KP_ENTER},
                        {ImGuiKey_A, GLFW_KEY_A},            {ImGuiKey_C, GLFW_KEY_C},
                        {ImGuiKey_V, GLFW_KEY_V},            {ImGuiKey_X, GLFW_KEY_X},
                        {ImGuiKey_Y, GLFW_KEY_Y},            {ImGuiKey_Z, GLFW_KEY_Z}};
  for (const auto& m : map) io.KeyMap[m[0]] = m[1];
}

}  // namespace mofa

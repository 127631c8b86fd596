#include "window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "app.h"
#include "gl/gl.h"
#include "imgui_setup.h"

namespace mofa {
namespace {

std::string g_glfw_error;
void on_glfw_error(int code, const char* message) { g_glfw_error = message ? message : "unknown error"; }

void* glfw_proc(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

// ImGui 1.86 sees a key as held or not when a frame starts, so a press and
// its release inside one frame (a quick tap while llvmpipe draws a slow
// frame, or xdotool) would be lost: Enter in a field, Space, K. A release of
// a key pressed since the last frame is passed on after that frame.
std::vector<int> g_pressed_this_frame;
std::vector<std::array<int, 4>> g_deferred_releases;  // key, scancode, action, mods

void on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
  if (action == GLFW_RELEASE &&
      std::find(g_pressed_this_frame.begin(), g_pressed_this_frame.end(), key) != g_pressed_this_frame.end()) {
    g_deferred_releases.push_back({key, scancode, action, mods});
    return;
  }
  if (action == GLFW_PRESS) g_pressed_this_frame.push_back(key);
  ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
}

// True when it released any: the next frame must come at once to see them.
bool release_deferred_keys(GLFWwindow* window) {
  g_pressed_this_frame.clear();
  for (const auto& k : g_deferred_releases) ImGui_ImplGlfw_KeyCallback(window, k[0], k[1], k[2], k[3]);
  const bool any = !g_deferred_releases.empty();
  g_deferred_releases.clear();
  return any;
}

int no_window(const std::string& why) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  std::fprintf(stderr,
               "mofa-editor: cannot open a window: %s\n"
               "  (DISPLAY=%s, WAYLAND_DISPLAY=%s)\n"
               "  Without a display, render headless: mofa-editor --headless [--open FILE] --screenshot OUT.png\n"
               "  or run under a virtual display: xvfb-run -s '-screen 0 1280x800x24' mofa-editor\n",
               why.c_str(), display ? display : "(unset)", wayland ? wayland : "(unset)");
  return 1;
}

}  // namespace

int run_window(const std::string& open_path, const std::string& model_path) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) return no_window(g_glfw_error);
  // Freed on every way out, in this order: the window, then GLFW.
  struct Glfw {
    ~Glfw() { glfwTerminate(); }
  } glfw;
  struct WindowDeleter {
    void operator()(GLFWwindow* w) const { glfwDestroyWindow(w); }
  };
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  const std::unique_ptr<GLFWwindow, WindowDeleter> owned(glfwCreateWindow(1280, 800, "MoFA Studio", nullptr, nullptr));
  GLFWwindow* window = owned.get();
  if (!window) return no_window(g_glfw_error);
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  std::string error;
  if (!gl::load(&glfw_proc, &error)) return no_window(error);
  setup_imgui();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  glfwSetKeyCallback(window, on_key);  // in place of the backend's, which it calls
  int status = 0;
  {
    App app;
    if (!app.init(&error)) {
      std::fprintf(stderr, "mofa-editor: %s\n", error.c_str());
      status = 1;
    } else {
      if (!model_path.empty()) app.set_model_path(model_path);
      if (!open_path.empty() && !app.open(open_path, &error)) std::fprintf(stderr, "mofa-editor: %s\n", error.c_str());
      app.check_recovery();
      double last = glfwGetTime();
      bool busy = true;
      while (!app.wants_quit()) {
        // Idle, it waits for input, drawing 5 frames a second meanwhile
        // (autosave and the status line keep their time): 13% of a core
        // under llvmpipe instead of all of one (App::busy).
        if (busy) glfwPollEvents();
        else glfwWaitEventsTimeout(0.2);
        if (glfwWindowShouldClose(window)) {
          glfwSetWindowShouldClose(window, GLFW_FALSE);
          app.request_quit();  // asks about unsaved changes
        }
        const double now = glfwGetTime();
        ImGui_ImplGlfw_NewFrame();
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window, &fw, &fh);
        app.frame(static_cast<float>(now - last), fw, fh);
        busy = release_deferred_keys(window) || app.busy();
        last = now;
        if (const std::string shot = app.take_screenshot_request(); !shot.empty()) {
          std::string e;
          if (!App::save_screenshot(shot, fw, fh, &e)) std::fprintf(stderr, "mofa-editor: %s\n", e.c_str());
          else std::printf("mofa-editor: wrote %s\n", shot.c_str());
          std::fflush(stdout);
        }
        glfwSwapBuffers(window);
      }
      app.shutdown();
    }
  }
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return status;
}

}  // namespace mofa

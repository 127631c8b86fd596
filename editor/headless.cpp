#include "headless.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes

#include "app.h"
#include "gl/gl.h"
#include "imgui_setup.h"
#include "io/png.h"
#include "osmesa_context.h"
#include "script.h"

namespace mofa {
namespace {

constexpr float kFrameDt = 1.0f / 60.0f;  // simulated time per frame: deterministic pixels

struct Runner {
  App& app;
  int w, h;

  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      ImGuiIO& io = ImGui::GetIO();
      io.DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
      io.DeltaTime = kFrameDt;
      app.frame(kFrameDt, w, h);
      io.MouseWheel = 0.0f;
      // A frame that started the model waits for it without drawing, so the
      // frames after it (the result, playback) do not depend on the
      // machine's speed.
      while (app.generating()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  bool screenshot(const std::string& path, std::string* error) { return App::save_screenshot(path, w, h, error); }

  bool run(const ScriptEvent& e, std::string* error) {
    ImGuiIO& io = ImGui::GetIO();
    auto num = [&](int i) { return static_cast<float>(std::atof(e.args[i].c_str())); };
    auto button = [&] { return e.args.empty() || e.args[0] == "left" ? 0 : e.args[0] == "right" ? 1 : 2; };
    if (e.op == "move") {
      io.MousePos = ImVec2(num(0), num(1));
      step();
    } else if (e.op == "down" || e.op == "up") {
      io.MouseDown[button()] = e.op == "down";
      step();
    } else if (e.op == "click") {
      io.MousePos = ImVec2(num(0), num(1));
      step();
      io.MouseDown[0] = true;
      step();
      io.MouseDown[0] = false;
      step();
    } else if (e.op == "drag") {
      io.MousePos = ImVec2(num(0), num(1));
      io.KeyShift = e.args.size() == 5;  // "shift"
      step();
      io.MouseDown[0] = true;
      step();
      for (int i = 1; i <= 8; ++i) {
        io.MousePos = ImVec2(num(0) + (num(2) - num(0)) * i / 8.0f, num(1) + (num(3) - num(1)) * i / 8.0f);
        step();
      }
      io.MouseDown[0] = false;
      io.KeyShift = false;
      step();
    } else if (e.op == "wheel") {
      io.MouseWheel = num(0);
      step();
    } else if (e.op == "key") {
      int code = 0;
      bool ctrl = false, shift = false;
      parse_script_key(e.args[0], &code, &ctrl, &shift);
      io.KeyCtrl = ctrl;
      io.KeyShift = shift;
      io.KeysDown[code] = true;
      step();
      io.KeysDown[code] = false;
      io.KeyCtrl = io.KeyShift = false;
      step();
    } else if (e.op == "type") {
      for (char c : e.args[0]) io.AddInputCharacter(static_cast<unsigned char>(c));
      step();
    } else if (e.op == "frames") {
      step(std::max(0, static_cast<int>(num(0))));
    } else if (e.op == "screenshot") {
      return screenshot(e.args[0], error);
    }
    return true;
  }
};

// The viewport at `count` frames spread over the clip, tiled five to a row,
// left to right, top to bottom.
bool write_filmstrip(App& app, Runner& r, const HeadlessOptions& o, std::string* error) {
  const int count = o.filmstrip, cols = std::min(count, 5), rows = (count + cols - 1) / cols;
  int vx = 0, vy = 0, vw = 0, vh = 0;
  app.viewport_rect(&vx, &vy, &vw, &vh);
  std::vector<uint8_t> sheet(static_cast<size_t>(cols) * vw * rows * vh * 3, 0);
  for (int i = 0; i < count; ++i) {
    const float f = count > 1 ? static_cast<float>(app.last_frame()) * i / (count - 1) : 0.0f;
    app.set_frame(std::round(f));
    r.step(2);
    const std::vector<uint8_t> tile = App::read_pixels_rgb(vx, vy, vw, vh);
    const int cx = (i % cols) * vw, cy = (i / cols) * vh;
    for (int y = 0; y < vh; ++y)
      std::copy_n(tile.data() + static_cast<size_t>(y) * vw * 3, static_cast<size_t>(vw) * 3,
                  sheet.data() + (static_cast<size_t>(cy + y) * cols * vw + cx) * 3);
  }
  return write_png_rgb(o.screenshot, cols * vw, rows * vh, sheet, error);
}

}  // namespace

int run_headless(const HeadlessOptions& o) {
  auto fail = [](const std::string& m) {
    std::fprintf(stderr, "mofa-editor: %s\n", m.c_str());
    return 1;
  };
  std::vector<ScriptEvent> events;
  std::string error;
  if (!o.script.empty() && !read_script(o.script, &events, &error)) return fail(error);

  OsMesaContext ctx;
  if (!ctx.create(o.width, o.height, &error) || !gl::load(&OsMesaContext::get_proc, &error)) return fail(error);
  setup_imgui();
  int status = 0;
  {
    App app;
    app.set_headless(true);
    if (!app.init(&error)) {
      status = fail(error);
    } else if (app.set_follow(o.follow), !o.open.empty() && !app.open(o.open, &error)) {
      status = fail(error);
    } else {
      app.set_frame(static_cast<float>(o.frame));
      app.select_joint(o.select_joint);
      if (o.follow) app.set_follow(true);  // frames the body at --frame
      if (!o.model.empty()) app.set_model_path(o.model);
      if (o.autosave_seconds > 0) app.set_autosave(o.autosave_seconds);
      if (o.recover) app.check_recovery();
      Runner r{app, o.width, o.height};
      ImGui::GetIO().MousePos = ImVec2(-1, -1);  // no hover unless a script moves the mouse
      r.step(3);  // ImGui settles auto-sized windows over the first frames
      for (const ScriptEvent& e : events) {
        if (!r.run(e, &error)) {
          status = fail(error);
          break;
        }
        if (app.wants_quit()) break;  // as the window closes: the rest of the script is not run
      }
      // A script that quit ends the run there: no benchmark, no --screenshot.
      const bool quit = app.wants_quit();
      if (quit) {
        app.shutdown();
        std::printf("quit\n");
      }
      if (status == 0 && !quit && o.bench_frames > 0) {
        app.set_playing(true);
        std::vector<double> ms;
        for (int i = 0; i < o.bench_frames; ++i) {
          const auto t0 = std::chrono::steady_clock::now();
          r.step();
          glFinish();
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::vector<double> sorted = ms;
        std::sort(sorted.begin(), sorted.end());
        double sum = 0;
        for (double v : ms) sum += v;
        const double p95 = sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.95 * sorted.size()))];
        std::printf("%d frames at %dx%d: mean %.2f ms, p95 %.2f ms, max %.2f ms\n", o.bench_frames, o.width,
                    o.height, sum / ms.size(), p95, sorted.back());
        const nlohmann::json j = {{"bench", "editor_frames"}, {"frames", o.bench_frames}, {"width", o.width},
                                  {"height", o.height},      {"mean_ms", sum / ms.size()}, {"p95_ms", p95},
                                  {"max_ms", sorted.back()}};
        std::printf("%s\n", j.dump().c_str());
      }
      if (status == 0 && !quit) {
        if (o.filmstrip > 0) {
          if (!write_filmstrip(app, r, o, &error)) status = fail(error);
        } else if (!o.screenshot.empty() && !r.screenshot(o.screenshot, &error)) {
          status = fail(error);
        }
      }
    }
  }
  ImGui::DestroyContext();
  return status;
}

}  // namespace mofa

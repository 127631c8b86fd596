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


// Drags the middle path point round a 20 cm circle, one step a frame, in
// real time (the model runs beside the frames, as in the window). An input's
// update time runs from its edit to the first frame showing a clip generated
// from it or a later input: a superseded input counts as shown by the newer.
bool bench_drag(App& app, Runner& r, int n, std::string* error) {
  const std::vector<PathPoint> path = app.document().data().path;
  if (path.empty()) return *error = "--bench-drag needs a document with a path", false;
  const PathPoint p = path[path.size() / 2];
  if (!app.document().data().generated) {  // as a user would: Ctrl+G first, then drag
    app.generate();
    r.step();
  }
  using Clock = std::chrono::steady_clock;
  std::vector<std::pair<uint64_t, Clock::time_point>> inputs;  // change count after the edit, when
  std::vector<double> update_ms, frame_ms;
  size_t credited = 0;
  uint64_t last_shown = app.shown_changes();
  int updates = 0;
  auto frame = [&] {
    const Clock::time_point t0 = Clock::now();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(r.w), static_cast<float>(r.h));
    io.DeltaTime = kFrameDt;
    app.frame(kFrameDt, r.w, r.h);
    glFinish();
    const Clock::time_point t1 = Clock::now();
    frame_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    const uint64_t shown = app.shown_changes();
    if (shown != last_shown) ++updates, last_shown = shown;
    for (; credited < inputs.size() && inputs[credited].first <= shown; ++credited)
      update_ms.push_back(std::chrono::duration<double, std::milli>(t1 - inputs[credited].second).count());
  };
  for (int i = 0; i < n; ++i) {
    const float a = 6.2831853f * static_cast<float>(i + 1) / n;
    const Clock::time_point t = Clock::now();
    if (!app.drag_path_point(p.frame, p.x + 20.0f * std::sin(a), p.z + 20.0f * (1.0f - std::cos(a)), i == n - 1))
      return *error = "--bench-drag: the path point would not move", false;
    inputs.emplace_back(app.document().change_count(), t);
    frame();
  }
  // The last input's preview and the release pass, up to 10 s.
  for (const Clock::time_point end = Clock::now() + std::chrono::seconds(10);
       (credited < inputs.size() || app.generating()) && Clock::now() < end;)
    frame();
  if (update_ms.empty()) return *error = "--bench-drag: no result was shown (is a model there?)", false;
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
  };
  double mean = 0;
  for (double v : frame_ms) mean += v / frame_ms.size();
  const double drag_frames = static_cast<double>(n);
  std::printf("%d drag frames at %dx%d, %d frames of the clip: update p50 %.1f ms, p95 %.1f ms; frames mean %.2f ms, "
              "max %.2f ms; %d updates\n",
              n, r.w, r.h, app.document().data().settings.frames, pct(update_ms, 0.5), pct(update_ms, 0.95), mean,
              pct(frame_ms, 1.0), updates);
  const nlohmann::json j = {{"bench", "editor_drag"},
                            {"drag_frames", n},
                            {"clip_frames", app.document().data().settings.frames},
                            {"update_p50_ms", pct(update_ms, 0.5)},
                            {"update_p95_ms", pct(update_ms, 0.95)},
                            {"frame_mean_ms", mean},
                            {"frame_max_ms", pct(frame_ms, 1.0)},
                            {"updates", updates},
                            {"frames_per_update", drag_frames / std::max(1, updates)}};
  std::printf("%s\n", j.dump().c_str());
  return true;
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
      app.set_live(o.live || o.bench_drag > 0);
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
      if (status == 0 && !quit && o.bench_drag > 0 && !bench_drag(app, r, o.bench_drag, &error)) status = fail(error);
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

// mofa-editor: the window, or with --headless one rendered frame / a
// frame-time benchmark through OSMesa (flags below; scripts depend on them).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "headless.h"
#include "model/runtime.h"
#include "window.h"

namespace {

const char kUsage[] =
    "usage: mofa-editor [--model M.mofa] [FILE]\n"
    "       mofa-editor --headless [--open FILE] [--frame N] [--size WxH] [--select JOINT_INDEX]\n"
    "                   [--script FILE] [--bench-frames N] [--follow] [--filmstrip N] [--screenshot OUT.png]\n"
    "                   [--autosave-seconds S] [--recover] [--live] [--bench-drag N]\n"
    "  FILE / --open FILE   a project (.json) or a clip (.bvh)\n"
    "  --model M.mofa       the model Generate uses (default: assets/models/mofa-cpu.mofa)\n"
    "  --headless           no window system: render through OSMesa (llvmpipe)\n"
    "  --frame N            playhead at frame N      --size WxH  image size (default 1280x720)\n"
    "  --script FILE        input events (editor/script.h)\n"
    "  --bench-frames N     play N frames; last stdout line is JSON with mean_ms and p95_ms\n"
    "  --screenshot OUT.png the full UI after the frames ran\n"
    "  --follow             the camera follows the character (the window's default; headless it is\n"
    "                       off, so scripted clicks land where they were written)\n"
    "  --filmstrip N        with --screenshot: N viewport crops at frames spread over the clip\n"
    "  --autosave-seconds S autosave into $MOFA_STATE_DIR/recovery.json every S seconds of frames (60 a second)\n"
    "  --recover            offer that recovery file, as the window does at start-up\n"
    "  --live               live mode on (the window's default; headless it is off)\n"
    "  --bench-drag N       drag the document's middle path point round a 20 cm circle for N frames\n"
    "                       in live mode, in real time; last stdout line is JSON (update_p50_ms,\n"
    "                       update_p95_ms, frame_mean_ms, frame_max_ms, updates)\n";

bool to_int(const char* s, int lo, int hi, int* out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (!*s || *end || v < lo || v > hi) return false;
  *out = static_cast<int>(v);
  return true;
}

int usage(const std::string& why) {
  std::fprintf(stderr, "mofa-editor: %s\n%s", why.c_str(), kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  mofa::setup_runtime();
  // Idle OpenMP workers (LibTorch, OpenBLAS) must sleep, not spin, beside the UI thread.
  setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
  mofa::HeadlessOptions o;
  bool headless = false;
  std::string positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char** out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    const char* v = nullptr;
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--headless") {
      headless = true;
    } else if (a == "--open") {
      if (!value(&v)) return usage("--open needs a file");
      o.open = v;
    } else if (a == "--screenshot") {
      if (!value(&v)) return usage("--screenshot needs a file");
      o.screenshot = v;
    } else if (a == "--script") {
      if (!value(&v)) return usage("--script needs a file");
      o.script = v;
    } else if (a == "--frame") {
      if (!value(&v) || !to_int(v, 0, 1 << 20, &o.frame)) return usage("--frame needs a frame number >= 0");
    } else if (a == "--select") {
      if (!value(&v) || !to_int(v, 0, 1 << 16, &o.select_joint)) return usage("--select needs a joint index");
    } else if (a == "--model") {
      if (!value(&v)) return usage("--model needs a .mofa file");
      o.model = v;
    } else if (a == "--follow") {
      o.follow = true;
    } else if (a == "--autosave-seconds") {
      if (!value(&v) || !to_int(v, 1, 3600, &o.autosave_seconds)) return usage("--autosave-seconds needs 1..3600");
    } else if (a == "--recover") {
      o.recover = true;
    } else if (a == "--filmstrip") {
      if (!value(&v) || !to_int(v, 1, 100, &o.filmstrip)) return usage("--filmstrip needs a count 1..100");
    } else if (a == "--live") {
      o.live = true;
    } else if (a == "--bench-drag") {
      if (!value(&v) || !to_int(v, 1, 1 << 20, &o.bench_drag)) return usage("--bench-drag needs a count >= 1");
    } else if (a == "--bench-frames") {
      if (!value(&v) || !to_int(v, 1, 1 << 20, &o.bench_frames)) return usage("--bench-frames needs a count >= 1");
    } else if (a == "--size") {
      int w = 0, h = 0;
      if (!value(&v) || std::sscanf(v, "%dx%d", &w, &h) != 2 || w < 64 || h < 64 || w > 8192 || h > 8192)
        return usage("--size needs WxH, each 64..8192");
      o.width = w, o.height = h;
    } else if (!a.empty() && a[0] == '-') {
      return usage("unknown option " + a);
    } else if (positional.empty()) {
      positional = a;
    } else {
      return usage("one file at most");
    }
  }
  if (o.open.empty()) o.open = positional;
  if (!headless) {
    if (!o.screenshot.empty() || o.bench_frames > 0 || !o.script.empty() || o.filmstrip > 0 ||
        o.autosave_seconds > 0 || o.recover || o.live || o.bench_drag > 0)
      return usage("--screenshot, --script, --filmstrip, --bench-frames, --bench-drag, --live, --autosave-seconds "
                   "and --recover need --headless");
    return mofa::run_window(o.open, o.model);
  }
  return mofa::run_headless(o);
}

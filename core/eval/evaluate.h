// The `mofa eval` protocol (docs/metrics.md): for every window, K keyframes
// drawn over it (deterministic for the seed), the window's trajectory on
// every frame, N samples, and every metric of eval/metrics.h plus FID;
// mean and standard deviation over repeats. The method is a function so the
// model and the interpolation baseline go through the same code.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clip/clip.h"
#include "model/generate_request.h"

namespace mofa {

class MotionEncoder;

// Answers a request with request.candidates clips (or fewer: the baseline
// gives one). False with *error.
using EvalMethod = std::function<bool(const GenerateRequest&, std::vector<Clip>*, std::string*)>;

struct EvalOptions {
  std::vector<int> ks = {1, 3, 5, 7, 10};
  int samples = 2;  // per condition; diversity needs >= 2
  int repeats = 2;  // draws of keyframes and noise; the std is over these
  uint64_t seed = 0;
  bool unpaired = false;    // trajectory of window w, keyframe poses (no roots) of another window
  bool exact_path = false;  // impute the trajectory (Traj.err then measures only the keyframes' roots)
  // > 0: the path is drawn, not captured: points traced off the window's
  // root every this many seconds (and at its last frame), a strafe's or a
  // backwards walk's heading marked where it turns more than kDrawnTurnDeg
  // from the spline, sent as the editor sends it (path/path_spline.h:
  // request_path, the spline on every frame, or the points alone with
  // drawn_waypoints). Traj.err still measures against the capture.
  float drawn_every_s = 0.0f;
  bool drawn_waypoints = false;
  // Keyframes as conditions only, not imputed (the paper's protocol; K-MPJPE
  // then measures how well the model meets them).
  bool keys_as_conditions = false;
  int steps = 35;
  std::string sampler = "dpmpp";  // GenerateRequest::sampler
  float blend_seconds = 2.0f;  // GenerateRequest::blend_seconds
  float path_guidance = 1.0f;  // GenerateRequest::path_guidance
  float path_fit_seconds = 0.0f;  // GenerateRequest::path_fit_seconds (0: the path imputed, the old protocol)
  // Frames where a long clip's windows meet (model/long_windows.h: every
  // window's first and last frame inside the clip); with any, JS and FS are
  // also reported within kSeamRadius of them and on the rest.
  std::vector<int> seams;
};
constexpr int kSeamRadius = 10;
constexpr float kDrawnTurnDeg = 45.0f;

struct MetricStat {
  double mean = 0.0, std = 0.0;
};

// The metric names, in table order: mpjpe kmpjpe traj_err traj_err_xz path_err (the root's ground
// distance from the path it was sent) diversity fid fs stance js js_key mf, and
// with seams js_seam js_rest fs_seam fs_rest.
const std::vector<std::string>& eval_metric_names();

struct EvalResult {
  std::string method;
  int windows = 0;
  double seconds = 0.0;
  int reference_windows = 0;
  // FID of as many reference windows as one repeat generates (evenly spread)
  // against all of them: what a perfect method would score at this sample size.
  double real_fid_floor = 0.0;
  std::map<std::string, double> real;                  // fs, js, mf of the real windows themselves
  std::map<int, std::map<std::string, MetricStat>> k;  // K -> metric -> stat
  nlohmann::json options;
};

// Called after each generation (done of total); false stops with "cancelled".
using EvalProgress = std::function<bool(int done, int total)>;

// windows: canonicalised clips at 20 fps (window_clip), at least 10 frames
// each and at least two for --unpaired. reference: real windows FID compares
// against (the evaluated windows when empty). encoder may be null (FID is
// then not computed and reported as -1); a generated clip longer than the
// encoder's window is embedded by its middle window.
bool evaluate(const std::vector<Clip>& windows, const std::vector<Clip>& reference, const EvalMethod& method,
              const MotionEncoder* encoder, const EvalOptions& options, const EvalProgress& progress,
              EvalResult* out, std::string* error);

// {"method", "windows", "seconds", "real_fid_floor", "real": {...},
//  "options": {...}, "k": {"5": {"mpjpe": {"mean", "std"}, ...}}}
nlohmann::json eval_result_json(const EvalResult& r);

// K keyframe frames of [0, frames) drawn without replacement, sorted.
std::vector<int> draw_key_frames(int frames, int k, uint64_t seed);

}  // namespace mofa

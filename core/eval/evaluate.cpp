#include "eval/evaluate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "clip/window.h"
#include "eval/frechet.h"
#include "eval/metrics.h"
#include "path/path_spline.h"
#include "model/motion_encoder.h"

namespace mofa {
namespace {

uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

MetricStat stat_of(const std::vector<double>& v) {
  MetricStat s;
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double var = 0.0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(var / (v.size() - 1)) : 0.0;
  return s;
}

}  // namespace

const std::vector<std::string>& eval_metric_names() {
  static const std::vector<std::string> names = {
      "mpjpe", "kmpjpe", "traj_err", "traj_err_xz", "path_err", "diversity", "fid",     "fs",
      "stance", "js",    "js_key",   "mf",          "js_seam",  "js_rest",   "fs_seam", "fs_rest"};
  return names;
}

std::vector<int> draw_key_frames(int frames, int k, uint64_t seed) {
  std::vector<int> all(frames);
  std::iota(all.begin(), all.end(), 0);
  std::mt19937_64 rng(seed);
  k = std::min(k, frames);
  for (int i = 0; i < k; ++i)
    std::swap(all[i], all[i + static_cast<int>(rng() % static_cast<uint64_t>(frames - i))]);
  all.resize(k);
  std::sort(all.begin(), all.end());
  return all;
}

bool evaluate(const std::vector<Clip>& windows, const std::vector<Clip>& reference_in,
              const EvalMethod& method, const MotionEncoder* encoder, const EvalOptions& o,
              const EvalProgress& progress, EvalResult* out, std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(windows.size());
  if (n < 1 || (o.unpaired && n < 2)) return *error = "too few windows to evaluate", false;
  for (const Clip& w : windows)
    if (w.num_frames < 10) return *error = "a window has fewer than 10 frames", false;
  EvalResult r;
  r.windows = n;
  r.options = {{"ks", o.ks},
               {"samples", o.samples},
               {"repeats", o.repeats},
               {"seed", o.seed},
               {"unpaired", o.unpaired},
               {"exact_path", o.exact_path},
               {"keys_as_conditions", o.keys_as_conditions},
               {"steps", o.steps},
               {"sampler", o.sampler},
               {"seams", o.seams}};

  // Real motion: the reference of FID.
  FeatureMoments real_moments;
  const std::vector<Clip>& reference = reference_in.empty() ? windows : reference_in;
  r.reference_windows = static_cast<int>(reference.size());
  if (encoder) {
    std::vector<float> f;
    if (!encoder->embed(reference, &f, error)) return false;
    const int dim = encoder->config().features;
    real_moments = feature_moments(f, dim);
    const int m = static_cast<int>(reference.size());
    const int count = std::min(m, n * o.samples);
    std::vector<float> part;
    for (int i = 0; i < count; ++i) {
      const int row = static_cast<int>(static_cast<int64_t>(i) * m / count);
      part.insert(part.end(), f.begin() + static_cast<size_t>(row) * dim,
                  f.begin() + static_cast<size_t>(row + 1) * dim);
    }
    r.real_fid_floor = frechet_distance(feature_moments(part, dim), real_moments);
  }
  // The windows' joint positions: MPJPE's truth, and what FS/JS/MF measure on capture.
  std::vector<Positions> truths;
  double real_fs = 0, real_js = 0, real_mf = 0, real_stance = 0;
  for (const Clip& w : windows) {
    truths.emplace_back(w);
    const Positions& p = truths.back();
    real_fs += foot_sliding_cm(p), real_js += joint_smoothness(p), real_mf += motion_fluency(p);
    real_stance += stance_share(p);
  }
  r.real = {{"fs", real_fs / n}, {"js", real_js / n}, {"mf", real_mf / n}, {"stance", real_stance / n}};

  const int total = static_cast<int>(o.ks.size()) * o.repeats * n;
  int done = 0;
  for (int k : o.ks) {
    std::map<std::string, std::vector<double>> per_repeat;
    for (int rep = 0; rep < o.repeats; ++rep) {
      std::map<std::string, double> sum;
      std::vector<Clip> generated;  // every sample of this repeat, for FID
      for (int w = 0; w < n; ++w) {
        const Clip& traj = windows[w];
        const uint64_t s = mix(mix(mix(o.seed, static_cast<uint64_t>(rep)), static_cast<uint64_t>(k)), w);
        // The unpaired partner: a different window for every (repeat, window).
        const int partner =
            o.unpaired ? (w + 1 + static_cast<int>(mix(s, 1) % static_cast<uint64_t>(n - 1))) % n : w;
        const Clip& keys_from = windows[partner];
        const int frames = std::min(traj.num_frames, keys_from.num_frames);
        GenerateRequest req = request_from_clip(traj, 0);
        req.frames = frames;
        req.path.resize(frames);
        if (o.drawn_every_s > 0) {
          const int every = std::max(1, static_cast<int>(std::lround(o.drawn_every_s * traj.fps)));
          req.path = request_path(control_points_from_clip(traj, traj.fps, frames, every, kDrawnTurnDeg),
                                  o.drawn_waypoints, false, frames);
        }
        req.exact_path = o.exact_path;
        req.exact_keyframes = !o.keys_as_conditions;
        req.steps = o.steps;
        req.sampler = o.sampler;
        req.blend_seconds = o.blend_seconds;
        req.path_guidance = o.path_guidance;
        req.path_fit_seconds = o.path_fit_seconds;
        req.seed = s;
        req.candidates = o.samples;
        const std::vector<int> key_frames = draw_key_frames(frames, k, mix(s, 2));
        for (int f : key_frames) {
          req.keyframes.push_back(keyframe_from_clip(keys_from, f));
          // A key on a drawn path stands on it (the editor keys it without a root).
          req.keyframes.back().has_root = !o.unpaired && o.drawn_every_s <= 0;
        }
        std::vector<Clip> clips;
        if (!method(req, &clips, error)) return false;
        if (clips.empty()) return *error = "the method returned no clip", false;
        std::vector<Positions> samples;
        double mpjpe = 0, kmpjpe = 0, traj_err = 0, traj_err_xz = 0, fs = 0, js = 0, js_key = 0, mf = 0,
               stance = 0, path_err = 0;
        for (const Clip& c : clips) {
          if (c.num_frames != frames || c.num_joints() != traj.num_joints())
            return *error = "the method returned a clip of another size", false;
          samples.emplace_back(c);
          const Positions& p = samples.back();
          if (!o.unpaired) mpjpe += mpjpe_cm(p, truths[w]);
          kmpjpe += kmpjpe_cm(c, keys_from, key_frames, o.unpaired || o.drawn_every_s > 0);
          traj_err += trajectory_error_cm(c, traj);
          traj_err_xz += trajectory_error_cm(c, traj, true);
          fs += foot_sliding_cm(p), js += joint_smoothness(p), mf += motion_fluency(p);
          stance += stance_share(p);
          path_err += path_error_cm(c, req.path);  // for a drawn path, not the capture's
          js_key += key_smoothness(p, key_frames);
          if (!o.seams.empty()) {
            const std::vector<char> near = frames_near(frames, o.seams, kSeamRadius);
            sum["js_seam"] += joint_smoothness_on(p, near, 1) / clips.size();
            sum["js_rest"] += joint_smoothness_on(p, near, 0) / clips.size();
            sum["fs_seam"] += foot_sliding_on(p, near, 1) / clips.size();
            sum["fs_rest"] += foot_sliding_on(p, near, 0) / clips.size();
          }
          generated.push_back(
              encoder && c.num_frames > encoder->config().frames
                  ? window_clip(c, (c.num_frames - encoder->config().frames) / 2, encoder->config().frames)
                  : c);
        }
        const double m = static_cast<double>(clips.size());
        sum["mpjpe"] += mpjpe / m;
        sum["kmpjpe"] += kmpjpe / m;
        sum["traj_err"] += traj_err / m;
        sum["traj_err_xz"] += traj_err_xz / m;
        sum["fs"] += fs / m;
        sum["stance"] += stance / m;
        sum["path_err"] += path_err / m;
        sum["js"] += js / m;
        sum["js_key"] += js_key / m;
        sum["mf"] += mf / m;
        sum["diversity"] += diversity_cm(samples);
        if (progress && !progress(++done, total)) return *error = "cancelled", false;
      }
      for (auto& [name, v] : sum) per_repeat[name].push_back(v / n);
      double fid = -1.0;
      if (encoder) {
        std::vector<float> f;
        if (!encoder->embed(generated, &f, error)) return false;
        fid = frechet_distance(feature_moments(f, encoder->config().features), real_moments);
      }
      per_repeat["fid"].push_back(fid);
    }
    for (const std::string& name : eval_metric_names()) {
      r.k[k][name] = stat_of(per_repeat[name]);
    }
    if (o.unpaired) r.k[k].erase("mpjpe");  // no ground truth for a made-up pairing
    if (o.seams.empty())
      for (const char* name : {"js_seam", "js_rest", "fs_seam", "fs_rest"}) r.k[k].erase(name);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *out = std::move(r);
  return true;
}

nlohmann::json eval_result_json(const EvalResult& r) {
  nlohmann::json ks = nlohmann::json::object();
  for (const auto& [k, metrics] : r.k) {
    nlohmann::json m = nlohmann::json::object();
    for (const auto& [name, s] : metrics) m[name] = {{"mean", s.mean}, {"std", s.std}};
    ks[std::to_string(k)] = m;
  }
  return {{"method", r.method},
          {"windows", r.windows},
          {"seconds", r.seconds},
          {"real", r.real},
          {"real_fid_floor", r.real_fid_floor},
          {"reference_windows", r.reference_windows},
          {"options", r.options},
          {"k", ks}};
}

}  // namespace mofa

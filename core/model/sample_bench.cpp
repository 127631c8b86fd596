#include "model/sample_bench.h"

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "clip/window.h"
#include "model/generate.h"
#include "model/long_windows.h"
#include "model/model_config.h"
#include "model/trained_model.h"

namespace mofa {
namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A chain of `joints` joints 10 cm apart: the random model's output only has
// to decode, not look like anyone.
Skeleton chain_skeleton(int joints) {
  Skeleton s;
  for (int j = 0; j < joints; ++j) {
    s.names.push_back("joint" + std::to_string(j));
    s.parents.push_back(j - 1);
    s.offsets.push_back(j == 0 ? Vec3(0, 90, 0) : Vec3(0, 10, 0));
    s.end_sites.push_back(Vec3(0.0f));
    s.has_end_site.push_back(j + 1 == joints ? 1 : 0);
  }
  return s;
}

bool random_model(const std::string& preset, uint64_t seed, TrainedModel* out, std::string* error) {
  TrainedModel m;
  if (!model_preset(preset, &m.config)) return fail(error, "unknown preset '" + preset + "' (cpu, paper)");
  torch::manual_seed(seed);
  m.model = MofaModel(m.config);
  m.model->eval();
  const size_t C = static_cast<size_t>(m.config.motion_channels());
  m.stats.mean.assign(C, 0.0f);
  m.stats.std.assign(C, 1.0f);
  m.skeleton = chain_skeleton(m.config.joints);
  *out = std::move(m);
  return true;
}

bool run(const SampleBenchOptions& o, SampleBenchResult* out, std::string* error) {
  if (o.frames < 1 || o.steps < 1 || o.repeats < 1 || o.threads < 0) return fail(error, "bad bench options");
  const int threads =
      o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(1);  // model/runtime.h: threads run whole forwards side by side

  TrainedModel m;
  SampleBenchResult r;
  if (o.model_path.empty()) {
    if (!random_model(o.preset, o.seed, &m, error)) return false;
    r.random_weights = true;
  } else if (!load_trained_model(o.model_path, &m, error)) {
    return false;
  }
  if (o.frames > kMaxRequestFrames) {
    return fail(error, "--frames " + std::to_string(o.frames) + " is longer than a request may be (" +
                           std::to_string(kMaxRequestFrames) + ")");
  }
  r.preset = m.config.preset;
  const int window = m.config.max_frames;
  r.windows = static_cast<int>(window_starts(o.frames, window, window_stride(window)).size());
  // model_forward_flops runs one forward with a counter in the model; done
  // before any generate() can share it.
  r.gflop_per_step = r.windows * model_forward_flops(m.model, std::min(o.frames, window)) / 1e9;
  const std::unique_ptr<MotionGenerator> gen = MotionGenerator::create(std::move(m), error);
  if (!gen) return false;
  gen->set_workers(threads);

  // The protocol: batch 1, DPM-Solver++, a keyframe every 30 frames and the
  // ground path on every frame (the conditions change nothing in the cost).
  // Median of `repeats` timed clips after a warm-up.
  auto time_clips = [&](int frames, double* median) {
    GenerateRequest request;
    request.frames = frames;
    request.steps = o.steps;
    request.sampler = "dpmpp";
    request.seed = o.seed;
    std::vector<Quat> rest(gen->skeleton().num_joints(), Quat(1, 0, 0, 0));
    for (int f = 0; f < frames; f += 30) request.keyframes.push_back({f, rest, true, Vec3(0, 90, f * 2.0f), {}});
    for (int f = 0; f < frames; ++f) request.path.push_back({f, 0.0f, f * 2.0f});
    std::vector<Clip> clips;
    if (!gen->generate(request, nullptr, &clips, error)) return false;  // warm-up
    std::vector<double> times;
    for (int i = 0; i < o.repeats; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      if (!gen->generate(request, nullptr, &clips, error)) return false;
      times.push_back(seconds_since(t0));
    }
    std::sort(times.begin(), times.end());
    *median = times[times.size() / 2];
    r.s_per_clip_min = times.front();
    return true;
  };
  if (o.frames > window && !time_clips(window, &r.window_s_per_clip)) return false;
  if (!time_clips(o.frames, &r.s_per_clip)) return false;
  r.s_per_motion_second = r.s_per_clip / (o.frames / kModelFps);
  r.threads = threads;
  r.frames = o.frames;
  r.steps = o.steps;
  r.repeats = o.repeats;
  r.ms_per_step = r.s_per_clip * 1000.0 / o.steps;
  r.achieved_gflops = r.gflop_per_step / (r.ms_per_step / 1000.0);
  r.sgemm_peak_gflops = matmul_peak_gflops(1024, false);
  *out = r;
  return true;
}

}  // namespace

double matmul_peak_gflops(int64_t n, bool bf16) {
  torch::NoGradGuard no_grad;
  const auto dtype = bf16 ? torch::kBFloat16 : torch::kFloat32;
  const torch::Tensor a = torch::randn({n, n}).to(dtype), b = torch::randn({n, n}).to(dtype);  // (n,n)
  torch::Tensor c = torch::empty({n, n}, dtype);                                                // (n,n)
  for (int i = 0; i < 2; ++i) torch::mm_out(c, a, b);
  const double flop = 2.0 * n * n * n;
  double best = 0.0;
  for (int batch = 0; batch < 4; ++batch) {
    const int reps = 4;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) torch::mm_out(c, a, b);
    best = std::max(best, reps * flop / seconds_since(t0) / 1e9);
  }
  return best;
}

bool run_sample_bench(const SampleBenchOptions& options, SampleBenchResult* out, std::string* error) {
  try {
    return run(options, out, error);
  } catch (const c10::Error& e) {
    return fail(error, std::string("bench sample: ") + e.what_without_backtrace());
  } catch (const std::exception& e) {
    return fail(error, std::string("bench sample: ") + e.what());
  }
}

}  // namespace mofa

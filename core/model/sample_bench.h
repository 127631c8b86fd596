// `mofa bench sample`: the paper's latency protocol (120 frames at 20 fps,
// batch 1, DPM-Solver++ 35 steps, FP32) and how close it gets to the CPU's
// matrix-multiply peak measured in the same run. No LibTorch in this header;
// cli/cmd_bench.cpp prints the result.
#pragma once

#include <cstdint>
#include <string>

namespace mofa {

struct SampleBenchOptions {
  std::string model_path;      // a .mofa file; empty: random weights of `preset`
  std::string preset = "cpu";  // model_preset name, used when model_path is empty
  int frames = 120;
  int steps = 35;
  int threads = 0;  // MotionGenerator::set_workers, one LibTorch thread each; 0 = hardware concurrency
  int repeats = 5;  // timed clips, after one warm-up clip
  uint64_t seed = 1;
};

struct SampleBenchResult {
  std::string preset;  // the model's config preset
  bool random_weights = false;
  int threads = 0, frames = 0, steps = 0, repeats = 0;
  double s_per_clip = 0;  // median over the repeats
  double s_per_clip_min = 0;
  double ms_per_step = 0;        // s_per_clip / steps (the whole sampler step: model, update, decode share)
  double gflop_per_step = 0;     // one forward at batch 1, counted from the model's matmuls
  double achieved_gflops = 0;    // gflop_per_step / (ms_per_step / 1000)
  double sgemm_peak_gflops = 0;  // best of torch::mm 1024 x 1024 float32, one thread
  double s_per_motion_second = 0;  // s_per_clip per second of motion (frames / 20)
  // Past the model's window (overlapping windows): the number of windows,
  // and the median of a window-length clip timed in the same run, so the
  // cost of length is a ratio on one machine state (0 otherwise).
  int windows = 1;
  double window_s_per_clip = 0;
};

// GFLOP/s of an n x n x n torch::mm in float32 or bfloat16 (oneDNN), best of
// a few timed batches after a warm-up, on the current LibTorch thread count:
// the peak `mofa bench sample` and `mofa bench train` measure themselves against.
double matmul_peak_gflops(int64_t n, bool bf16);

// Sets LibTorch's thread count (process-wide) to 1. False
// with *error for a model that does not load or a bad option.
bool run_sample_bench(const SampleBenchOptions& options, SampleBenchResult* out, std::string* error);

}  // namespace mofa

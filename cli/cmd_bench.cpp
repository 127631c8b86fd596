// mofa bench ...: speed figures, one JSON object on the last stdout line.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "args.h"
#include "commands.h"
#include "corpus_args.h"
#include "io/resources.h"
#include "model/generate_request.h"
#include "model/model_config.h"
#include "model/sample_bench.h"
#include "train/synthetic.h"
#include "train/trainer.h"
#include "workers.h"

namespace mofa::cli {
namespace {

const char kDataUsage[] =
    "usage: mofa bench data [--root DIR] [--threads N] [--repeats R]\n"
    "  Cold: parse every BVH under the root (no cache). Warm: load from the cache\n"
    "  written by the cold run (best of R, default 3), in this process (warm_s)\n"
    "  and in a new process (warm_new_process_s: `mofa data stats`, which also\n"
    "  pays for first touching the memory the clips take). JSON on the last line.\n";

// The load time a new `mofa data stats` process reports for the same root and
// cache; < 0 when it could not be run or parsed.
double new_process_load_s(const std::string& root, const std::string& cache_dir) {
  if (root.find('\'') != std::string::npos || cache_dir.find('\'') != std::string::npos) return -1.0;
  std::error_code ec;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec || self.find('\'') != std::string::npos) return -1.0;
  const std::string cmd =
      "MOFA_CACHE_DIR='" + cache_dir + "' '" + self + "' data stats --json --root '" + root + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1.0;
  std::string out;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  if (pclose(p) != 0) return -1.0;
  const size_t start = out.rfind('\n', out.size() >= 2 ? out.size() - 2 : 0);
  const nlohmann::json j =
      nlohmann::json::parse(out.substr(start == std::string::npos ? 0 : start + 1), nullptr, false);
  if (!j.is_object() || !j.value("from_cache", false)) return -1.0;
  return j.value("load_s", -1.0);
}

int bench_data(const Argv& argv) {
  Args args(argv, {"root", "threads", "repeats"}, {});
  if (args.help()) return std::printf("%s", kDataUsage), kExitOk;
  long threads = 0, repeats = 3;
  if (!args.ok() || !args.get_int("threads", 0, &threads) || !args.get_int("repeats", 3, &repeats))
    return usage_error(kDataUsage, args.error());
  if (!args.positional().empty() || threads < 0 || repeats < 1)
    return usage_error(kDataUsage, "bad arguments");

  CorpusOptions options = corpus_options(args);
  options.threads = static_cast<int>(threads);
  // A private cache folder, so the benchmark neither trusts nor clobbers the user's.
  const std::filesystem::path cache_dir =
      std::filesystem::temp_directory_path() / ("mofa-bench-cache-" + std::to_string(getpid()));
  options.cache_path = (cache_dir / "corpus.bin").string();
  std::error_code ec;
  std::filesystem::remove_all(cache_dir, ec);

  Corpus corpus;
  CorpusLoadReport cold, warm;
  std::string error;
  if (!load_corpus(options, &corpus, &error, &cold)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  std::printf("cold: %zu clips in %.3f s (%s)\n", corpus.clips.size(), cold.seconds,
              cold.cache_status.c_str());
  double best_warm = 1e30;
  for (long r = 0; r < repeats; ++r) {
    if (!load_corpus(options, &corpus, &error, &warm)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return kExitError;
    }
    if (!warm.from_cache) {
      std::fprintf(stderr, "mofa bench data: the cache was not used: %s\n", warm.cache_status.c_str());
      return kExitError;
    }
    best_warm = std::min(best_warm, warm.seconds);
    std::printf("warm %ld: %.3f s\n", r + 1, warm.seconds);
  }
  // default_cache_path names the file after the root; point the child at
  // the same file name inside our folder.
  std::filesystem::rename(options.cache_path,
                          cache_dir / std::filesystem::path(default_cache_path(options.root)).filename(), ec);
  const double fresh = ec ? -1.0 : new_process_load_s(options.root, cache_dir.string());
  std::filesystem::remove_all(cache_dir, ec);
  long frames = 0;
  for (const Clip& c : corpus.clips) frames += c.num_frames;
  const nlohmann::json j = {
      {"bench", "data"},
      {"clips", corpus.clips.size()},
      {"frames", frames},
      {"threads", threads ? threads : static_cast<long>(std::thread::hardware_concurrency())},
      {"cold_s", cold.seconds},
      {"warm_s", best_warm},
      {"warm_new_process_s", fresh}};
  std::printf("%s\n", j.dump().c_str());
  return kExitOk;
}

const char kSampleUsage[] =
    "usage: mofa bench sample [--model M | --preset cpu|paper] [--frames 120] [--steps 35]\n"
    "                         [--threads N] [--repeats R]\n"
    "  The paper's latency protocol: one clip of 120 frames at 20 fps, batch 1,\n"
    "  DPM-Solver++ 35 steps, FP32; median of R timed clips (default 5) after a\n"
    "  warm-up. gflop_per_step is counted from the model's matmuls; sgemm_peak_gflops\n"
    "  is torch::mm 1024 x 1024 on one thread in the same run. --threads N (default: all\n"
    "  cores) run windows and candidates side by side, one LibTorch thread each; a\n"
    "  one-window clip at batch 1 uses one.\n"
    "  --model M: a .mofa file (default: the shipped model). --preset: a randomly\n"
    "  initialised model of that preset instead, so the speed can be measured before\n"
    "  a model ships (same cost; the output says random_weights). --frames up to 2400:\n"
    "  past the model's window the clip is overlapping windows (windows), and a clip of\n"
    "  the window's length is timed in the same run (window_s_per_clip, length_cost =\n"
    "  s_per_clip / window_s_per_clip). JSON on the last line.\n";

int bench_sample(const Argv& argv) {
  Args args(argv, {"model", "preset", "frames", "steps", "threads", "repeats"}, {});
  if (args.help()) return std::printf("%s", kSampleUsage), kExitOk;
  long frames = 120, steps = 35, threads = 0, repeats = 5;
  if (!args.ok() || !args.get_int("frames", 120, &frames) || !args.get_int("steps", 35, &steps) ||
      !args.get_int("threads", 0, &threads) || !args.get_int("repeats", 5, &repeats))
    return usage_error(kSampleUsage, args.error());
  if (!args.positional().empty() || frames < 1 || frames > kMaxRequestFrames || steps < 1 || steps > 1000 || threads < 0 ||
      threads > 1024 || repeats < 1 || repeats > 1000)
    return usage_error(kSampleUsage, "bad arguments");
  if (args.has("model") && args.has("preset"))
    return usage_error(kSampleUsage, "give --model or --preset, not both");
  const std::string preset = args.get("preset", "cpu");
  if (preset != "cpu" && preset != "paper") return usage_error(kSampleUsage, "--preset is cpu or paper");

  SampleBenchOptions options;
  if (!args.has("preset")) {
    options.model_path = args.get("model", shipped_model_path());
    if (!args.has("model") && !std::filesystem::exists(options.model_path)) {
      std::fprintf(
          stderr,
          "mofa bench sample: no model at %s (train one with mofa train, pass --model, or use --preset "
          "cpu|paper for random weights)\n",
          options.model_path.c_str());
      return kExitError;
    }
  }
  options.preset = preset;
  options.frames = static_cast<int>(frames);
  options.steps = static_cast<int>(steps);
  options.threads = static_cast<int>(threads);
  options.repeats = static_cast<int>(repeats);
  SampleBenchResult r;
  std::string error;
  if (!run_sample_bench(options, &r, &error)) return command_error("bench sample", error);
  std::printf(
      "%s model (%s): %d frames, %d steps, %d threads: %.3f s per clip (best %.3f), %.2f ms per step\n",
      r.random_weights ? "randomly initialised" : "trained", r.preset.c_str(), r.frames, r.steps, r.threads,
      r.s_per_clip, r.s_per_clip_min, r.ms_per_step);
  if (r.windows > 1)
    std::printf("%d windows; one window's length took %.3f s in the same run: %.2fx\n", r.windows,
                r.window_s_per_clip, r.s_per_clip / r.window_s_per_clip);
  std::printf("%.3f GFLOP per step, %.1f GFLOP/s achieved, sgemm peak %.1f GFLOP/s (%.0f%%)\n",
              r.gflop_per_step, r.achieved_gflops, r.sgemm_peak_gflops,
              100.0 * r.achieved_gflops / r.sgemm_peak_gflops);
  const nlohmann::json j = {{"bench", "sample"},
                            {"model", r.random_weights ? std::string("random") : options.model_path},
                            {"preset", r.preset},
                            {"random_weights", r.random_weights},
                            {"threads", r.threads},
                            {"frames", r.frames},
                            {"steps", r.steps},
                            {"repeats", r.repeats},
                            {"s_per_clip", r.s_per_clip},
                            {"s_per_clip_min", r.s_per_clip_min},
                            {"ms_per_step", r.ms_per_step},
                            {"gflop_per_step", r.gflop_per_step},
                            {"achieved_gflops", r.achieved_gflops},
                            {"sgemm_peak_gflops", r.sgemm_peak_gflops},
                            {"fraction_of_peak", r.achieved_gflops / r.sgemm_peak_gflops},
                            {"s_per_motion_second", r.s_per_motion_second},
                            {"windows", r.windows},
                            {"window_s_per_clip", r.window_s_per_clip},
                            {"length_cost", r.windows > 1 ? r.s_per_clip / r.window_s_per_clip : 1.0}};
  std::printf("%s\n", j.dump().c_str());
  return kExitOk;
}

const char kTrainUsage[] =
    "usage: mofa bench train [--preset cpu|paper] [--size FIELDS] [--variant NAME] [--batch 64] [--steps 20]\n"
    "                        [--warmup 3] [--threads N] [--frames 120] [--weights rot=1,...,foot=0] [--nproc N]\n"
    "                        [--bf16]\n"
    "  Training steps (forward, losses, backward, clipping, AdamW, EMA) on synthetic\n"
    "  full-length batches (21 joints, 25% low quality), timed after the warm-up\n"
    "  steps. --nproc N: N worker processes, each on its shard of every batch (one thread\n"
    "  each unless --threads), as mofa train --nproc runs them. --size as mofa train's.\n"
    "  GFLOP per step is 3x the forward's matmuls (the backward's two products per\n"
    "  one), against torch::mm 1024^3 in fp32 and bf16 on all cores in the same run.\n"
    "  JSON: samples_per_s, s_per_step, achieved_gflops, fraction_of_bf16_peak, ...\n";

int bench_train(const Argv& argv) {
  std::set<std::string> valued = {"preset",  "size",    "variant", "batch",  "steps",
                                  "warmup",  "threads", "frames",  "weights"};
  valued.insert(kWorldOptions.begin(), kWorldOptions.end());
  Args args(argv, valued, {"bf16"});
  if (args.help()) return std::printf("%s%s", kTrainUsage, kWorldUsage), kExitOk;
  long batch = 64, steps = 20, warmup = 3, threads = 0, frames = 120;
  if (!args.ok() || !args.get_int("batch", 64, &batch) || !args.get_int("steps", 20, &steps) ||
      !args.get_int("warmup", 3, &warmup) || !args.get_int("threads", 0, &threads) ||
      !args.get_int("frames", 120, &frames))
    return usage_error(kTrainUsage, args.error());
  WorldArgs world_args;
  std::string error;
  if (!parse_world_args(args, &world_args, &error)) return usage_error(kTrainUsage, error);
  if (!args.positional().empty() || batch < 1 || steps < 1 || warmup < 0 || threads < 0 || frames < 3 ||
      batch < std::max(world_args.nproc, world_args.world.world))
    return usage_error(kTrainUsage, "bad arguments");
  ModelConfig model_config;
  const std::string preset = args.get("preset", "cpu");
  if (!model_preset(preset, &model_config))
    return usage_error(kTrainUsage, "unknown preset '" + preset + "'");
  if (args.has("size") && !apply_model_size(args.get("size"), &model_config, &error))
    return usage_error(kTrainUsage, error);
  if (args.has("variant") && !parse_variant(args.get("variant"), &model_config.variant))
    return usage_error(kTrainUsage, "unknown variant '" + args.get("variant") + "'");
  if (frames > model_config.max_frames)
    return usage_error(kTrainUsage, "--frames above the model's max_frames");
  TrainConfig config;
  config.batch = static_cast<int>(batch);
  config.bf16 = args.has("bf16");
  if (args.has("weights") && !parse_loss_weights(args.get("weights"), &config.weights, &error))
    return usage_error(kTrainUsage, error);
  if (world_args.nproc > 1)
    return launch_workers({"bench", "train"}, argv, world_args.nproc, std::filesystem::temp_directory_path());

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(threads > 0 ? static_cast<int>(threads) : world_args.parallel() ? 1 : cores);
  std::unique_ptr<Collective> world = Collective::join(world_args.world, &error);
  if (!world) return command_error("bench train", error);
  const Shard shard{world->rank(), world->world()};
  const int joints = model_config.joints;
  Trainer trainer(model_config, config, synthetic_skeleton(joints),
                  identity_stats(model_config.motion_channels()));
  trainer.set_total_steps(warmup + steps);
  // A few distinct batches, built before timing: the benchmark measures the
  // model's step, not the data pipeline.
  std::vector<Batch> batches;
  for (uint64_t i = 0; i < 4; ++i) {
    batches.push_back(shard_rows(synthetic_batch(joints, config, static_cast<int>(frames), i,
                                                 config.weights.foot > 0 || config.weights.contact > 0),
                                 shard));
  }
  for (long i = 0; i < warmup; ++i) trainer.train_step(batches[i % batches.size()], world.get());
  world->barrier();
  const auto t0 = std::chrono::steady_clock::now();
  double loss = 0.0;
  for (long i = 0; i < steps; ++i) loss = trainer.train_step(batches[i % batches.size()], world.get()).total;
  world->barrier();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (world->rank() != 0) return kExitOk;
  const double s_per_step = seconds / steps;
  std::printf("%ld steps of batch %ld x %ld frames in %.2f s on %d worker%s (last loss %.4f)\n", steps, batch,
              frames, seconds, world->world(), world->world() == 1 ? "" : "s", loss);
  const double gflop_per_step =
      3.0 * static_cast<double>(batch) * model_forward_flops(trainer.model(), static_cast<int>(frames)) / 1e9;
  const double achieved = gflop_per_step / s_per_step;
  // The other workers have left by now: the peak gets every core.
  const int worker_threads = torch::get_num_threads();
  torch::set_num_threads(cores);
  const double fp32_peak = matmul_peak_gflops(1024, false), bf16_peak = matmul_peak_gflops(1024, true);
  std::printf("%.2f GFLOP per step, %.1f GFLOP/s achieved; torch::mm on %d threads: fp32 %.1f, bf16 %.1f "
              "GFLOP/s (%.0f%% of bf16)\n",
              gflop_per_step, achieved, cores, fp32_peak, bf16_peak, 100.0 * achieved / bf16_peak);
  const nlohmann::json j = {{"bench", "train"},
                            {"preset", model_config.preset},
                            {"variant", variant_name(model_config.variant)},
                            {"batch", batch},
                            {"frames", frames},
                            {"steps", steps},
                            {"nproc", world->world()},
                            {"threads", worker_threads},
                            {"bf16", config.bf16},
                            {"parameters", parameter_count(trainer.model())},
                            {"samples_per_s", batch / s_per_step},
                            {"s_per_step", s_per_step},
                            {"gflop_per_step", gflop_per_step},
                            {"achieved_gflops", achieved},
                            {"fp32_peak_gflops", fp32_peak},
                            {"bf16_peak_gflops", bf16_peak},
                            {"fraction_of_bf16_peak", achieved / bf16_peak}};
  std::printf("%s\n", j.dump().c_str());
  return kExitOk;
}

}  // namespace

int cmd_bench(const Argv& argv) {
  const char kTop[] =
      "usage: mofa bench <data|sample|train> ...  (mofa bench data --help, mofa bench sample --help,\n"
      "       mofa bench train --help)\n";
  if (argv.empty()) return usage_error(kTop, "missing benchmark name");
  if (argv[0] == "--help" || argv[0] == "-h")
    return std::printf("%s%s%s%s", kTop, kDataUsage, kSampleUsage, kTrainUsage), kExitOk;
  if (argv[0] == "data") return bench_data(Argv(argv.begin() + 1, argv.end()));
  if (argv[0] == "train") return bench_train(Argv(argv.begin() + 1, argv.end()));
  if (argv[0] == "sample") return bench_sample(Argv(argv.begin() + 1, argv.end()));
  return usage_error(kTop, "unknown benchmark '" + argv[0] + "'");
}

}  // namespace mofa::cli

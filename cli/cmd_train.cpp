// mofa train: train a MoFA model on the corpus (core/train).
//
//   1. options, or on --resume the checkpoint's configs and plan
//   2. data: corpus -> TrainData (20 fps, split, mirrored, QADT pools, stats)
//   3. the loop: batch, step, progress line, val rows, checkpoints
//   4. the end (plan done, --hours spent, SIGINT/SIGTERM): checkpoint + model
//
// Files in --out DIR: checkpoint.pt (resume state), model.mofa (EMA weights,
// exported with every checkpoint), losses.csv and losses.png.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "args.h"
#include "commands.h"
#include "corpus_args.h"
#include "data/quality.h"
#include "model/model_config.h"
#include "train/batch.h"
#include "train/checkpoint.h"
#include "train/curriculum.h"
#include "train/loss_log.h"
#include "train/model_export.h"
#include "train/progress.h"
#include "train/train_data.h"
#include "train/trainer.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa train --out DIR (--hours H | --steps N) [options]\n"
    "  --out DIR               run folder: checkpoint.pt, model.mofa, losses.csv, losses.png\n"
    "  --hours H | --steps N   budget: wall-clock hours (steps planned from the measured speed)\n"
    "                          or a fixed step count; the curriculum and OneCycleLR span it\n"
    "  --resume                continue DIR's checkpoint (its configs and plan; data flags may be given "
    "again)\n"
    "  --preset cpu|paper      model size (default cpu)      --variant NAME  "
    "mofa|base|fusion|no-cim|no-lmrs|no-tami\n"
    "  --batch B (64)  --lr LR (1e-4, OneCycle max)  --seed S (0)  --ema-decay D (0.999)\n"
    "  --weights rot=1,traj=1,vel=1,acc=1,joint=1,foot=0   loss weights (any subset)\n"
    "  --quality MANIFEST      quality marks (QADT); --lq-ratio R (0.25) of each batch from the LQ pool\n"
    "  --lq-degraded on|off    degraded copies of HQ clips in the LQ pool (default: on when none is marked "
    "low)\n"
    "  --dl-share F --dl-mode drop|high|low   QADT study: a share F of the HQ train clips get degraded\n"
    "                          roots and are dropped, kept as high quality or marked low (default low)\n"
    "  --no-mirror             no mirrored copies of the train clips\n"
    "  --root DIR  --no-cache  corpus (default $MOFA_DATA_ROOT or data/bandai-namco-motion)\n"
    "  --threads N             LibTorch threads (default: all cores)\n"
    "  --checkpoint-minutes M (10)  --val-every N (steps; default plan/20)  --val-windows N (256)\n"
    "  --log-every N (50)      progress line interval when stdout is not a terminal\n";

constexpr const char* kCheckpointName = "checkpoint.pt";
constexpr int kPlanProbeSteps = 10;     // steps timed before an --hours plan is fixed
constexpr uint64_t kValSeed = 0x7A11D;  // fixed: every run validates on the same windows

volatile std::sig_atomic_t g_signal = 0;

void on_signal(int sig) {
  if (g_signal != 0) std::_Exit(128 + sig);  // a second signal: stop now
  g_signal = sig;
}

double now_s() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

nlohmann::json losses_json(const LossValues& v) {
  return {{"rot", v.rot},     {"traj", v.traj}, {"vel", v.vel},    {"acc", v.acc},
          {"joint", v.joint}, {"foot", v.foot}, {"total", v.total}};
}

// Everything about the run that is not in the Trainer: saved in the
// checkpoint's meta and reported in the model file.
struct RunState {
  std::string mode = "steps";  // "steps" or "hours"
  double hours = 0.0;
  bool planned = false;     // total_steps fixed (always for "steps")
  double s_per_step = 0.0;  // the speed the plan was made from
  int64_t samples = 0;
  double wall_s = 0.0;  // training time over every run so far
  int64_t val_every = 0;
  std::string root, quality;
  int lq_degraded = -1;
  double dl_share = 0.0;
  std::string dl_mode = "low";
  bool mirror = true;
  int val_windows = 256;
  nlohmann::json last_val;

  nlohmann::json json() const {
    return {{"plan", {{"mode", mode}, {"hours", hours}, {"planned", planned}, {"s_per_step", s_per_step}}},
            {"samples", samples},
            {"wall_s", wall_s},
            {"val_every", val_every},
            {"data",
             {{"root", root},
              {"quality", quality},
              {"lq_degraded", lq_degraded},
              {"dl_share", dl_share},
              {"dl_mode", dl_mode},
              {"mirror", mirror},
              {"val_windows", val_windows}}},
            {"last_val", last_val}};
  }
  bool from_json(const nlohmann::json& m, std::string* error) {
    try {
      const auto& p = m.at("plan");
      mode = p.at("mode").get<std::string>();
      hours = p.at("hours").get<double>();
      planned = p.at("planned").get<bool>();
      s_per_step = p.at("s_per_step").get<double>();
      samples = m.at("samples").get<int64_t>();
      wall_s = m.at("wall_s").get<double>();
      val_every = m.at("val_every").get<int64_t>();
      const auto& d = m.at("data");
      root = d.at("root").get<std::string>();
      quality = d.at("quality").get<std::string>();
      lq_degraded = d.at("lq_degraded").get<int>();
      dl_share = d.value("dl_share", 0.0);
      dl_mode = d.value("dl_mode", std::string("low"));
      mirror = d.at("mirror").get<bool>();
      val_windows = d.at("val_windows").get<int>();
      if (m.contains("last_val")) last_val = m["last_val"];
    } catch (const std::exception& e) {
      *error = std::string("checkpoint run state: ") + e.what();
      return false;
    }
    return true;
  }
};

}  // namespace

int cmd_train(const Argv& argv) {
  Args args(argv, {"out",         "hours",       "steps",     "preset",  "variant", "batch",
                   "lr",          "seed",        "ema-decay", "weights", "quality", "lq-ratio",
                   "lq-degraded", "dl-share",    "dl-mode",   "root",    "threads", "checkpoint-minutes",
                   "val-every",   "val-windows", "log-every"},
            {"resume", "no-mirror", "no-cache"});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  // Progress and val lines should reach a log file as they happen.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  double hours = 0, lr = 1e-4, lq_ratio = 0.25, dl_share = 0, checkpoint_minutes = 10, ema_decay = 0.999;
  long steps = 0, batch = 64, seed = 0, threads = 0, val_every = 0, val_windows = 256, log_every = 50;
  if (!args.ok() || !args.get_double("hours", 0, &hours) || !args.get_int("steps", 0, &steps) ||
      !args.get_int("batch", 64, &batch) || !args.get_double("lr", 1e-4, &lr) ||
      !args.get_int("seed", 0, &seed) || !args.get_double("ema-decay", 0.999, &ema_decay) ||
      !args.get_double("lq-ratio", 0.25, &lq_ratio) || !args.get_double("dl-share", 0, &dl_share) ||
      !args.get_int("threads", 0, &threads) ||
      !args.get_double("checkpoint-minutes", 10, &checkpoint_minutes) ||
      !args.get_int("val-every", 0, &val_every) || !args.get_int("val-windows", 256, &val_windows) ||
      !args.get_int("log-every", 50, &log_every)) {
    return usage_error(kUsage, args.error());
  }
  if (!args.positional().empty()) return usage_error(kUsage, "unexpected argument " + args.positional()[0]);
  if (!args.has("out")) return usage_error(kUsage, "--out DIR is required");
  const bool resume = args.has("resume");
  if (!resume && (args.has("hours") == args.has("steps")))
    return usage_error(kUsage, "give --hours H or --steps N");
  if (args.has("hours") && args.has("steps"))
    return usage_error(kUsage, "--hours and --steps exclude each other");
  if ((args.has("hours") && !(hours > 0)) || (args.has("steps") && steps < 1) || batch < 1 || !(lr > 0) ||
      seed < 0 || threads < 0 || !(checkpoint_minutes > 0) || val_every < 0 || val_windows < 0 ||
      log_every < 1 || !(lq_ratio >= 0 && lq_ratio <= 1) || !(dl_share >= 0 && dl_share < 1) ||
      !(ema_decay >= 0 && ema_decay < 1)) {
    return usage_error(kUsage, "bad option value");
  }
  int lq_degraded_flag = -1;
  if (args.has("lq-degraded")) {
    const std::string v = args.get("lq-degraded");
    if (v != "on" && v != "off") return usage_error(kUsage, "--lq-degraded takes on or off");
    lq_degraded_flag = v == "on";
  }
  TrainDataOptions::DlMode dl_mode_flag;
  if (!parse_dl_mode(args.get("dl-mode", "low"), &dl_mode_flag))
    return usage_error(kUsage, "--dl-mode takes drop, high or low");

  torch::set_num_threads(threads > 0 ? static_cast<int>(threads)
                                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  const std::string dir = args.get("out");
  const std::string checkpoint_path = dir + "/" + kCheckpointName;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return command_error("train", dir + ": " + ec.message());

  // 1. configs: from the flags, or the checkpoint's.
  ModelConfig model_config;
  TrainConfig config;
  FeatureStats stats;
  RunState run;
  CheckpointFile checkpoint;
  std::string error;
  if (resume) {
    if (!std::filesystem::exists(checkpoint_path))
      return command_error("train", checkpoint_path + ": no checkpoint to resume");
    if (!read_checkpoint(checkpoint_path, &checkpoint, &error) ||
        !checkpoint_configs(checkpoint.meta, &model_config, &config, &stats, &error) ||
        !run.from_json(checkpoint.meta, &error)) {
      return command_error("train", error);
    }
    for (const char* k :
         {"preset", "variant", "batch", "lr", "seed", "ema-decay", "weights", "lq-ratio", "hours", "steps"}) {
      if (args.has(k))
        std::fprintf(stderr, "mofa train: --resume keeps the checkpoint's settings; --%s ignored\n", k);
    }
    // Data flags may move (a corpus unpacked elsewhere); the windows must not.
    if (args.has("root")) run.root = args.get("root");
    if (args.has("quality")) run.quality = args.get("quality");
  } else {
    if (std::filesystem::exists(checkpoint_path)) {
      return command_error("train", dir + " already holds a run (" + kCheckpointName +
                                        "); pass --resume or choose another --out");
    }
    const std::string preset = args.get("preset", "cpu");
    if (!model_preset(preset, &model_config)) return usage_error(kUsage, "unknown preset '" + preset + "'");
    if (args.has("variant") && !parse_variant(args.get("variant"), &model_config.variant)) {
      return usage_error(kUsage, "unknown variant '" + args.get("variant") + "'");
    }
    config.batch = static_cast<int>(batch);
    config.lr_max = lr;
    config.seed = static_cast<uint64_t>(seed);
    config.ema_decay = ema_decay;
    config.lq_ratio = static_cast<float>(lq_ratio);
    if (args.has("weights") && !parse_loss_weights(args.get("weights"), &config.weights, &error)) {
      return usage_error(kUsage, error);
    }
    run.mode = args.has("hours") ? "hours" : "steps";
    run.hours = hours;
    run.planned = run.mode == "steps";
    run.root = args.get("root", default_corpus_root());
    run.quality = args.get("quality", "");
    run.lq_degraded = lq_degraded_flag;
    run.dl_share = dl_share;
    run.dl_mode = args.get("dl-mode", "low");
    run.mirror = !args.has("no-mirror");
    run.val_windows = static_cast<int>(val_windows);
  }
  config.frames = std::min(config.frames, model_config.max_frames);

  // 2. data.
  CorpusOptions corpus_opts;
  corpus_opts.root = run.root;
  if (!args.has("no-cache")) corpus_opts.cache_path = default_cache_path(run.root);
  Corpus corpus;
  CorpusLoadReport report;
  if (!load_corpus(corpus_opts, &corpus, &error, &report)) return command_error("train", error);
  std::printf("corpus %s: %zu clips (%s, %.1f s)\n", corpus.root.c_str(), corpus.clips.size(),
              report.from_cache ? "from cache" : report.cache_status.c_str(), report.seconds);
  if (!run.quality.empty()) {
    QualityManifest manifest;
    if (!load_quality_manifest(run.quality, &manifest, &error)) return command_error("train", error);
    apply_quality(manifest, &corpus);
  }
  TrainDataOptions data_options;
  data_options.frames = config.frames;
  data_options.mirror = run.mirror;
  data_options.lq_degraded = run.lq_degraded;
  data_options.dl_share = run.dl_share;
  if (!parse_dl_mode(run.dl_mode, &data_options.dl_mode))
    return command_error("train", "checkpoint: bad dl_mode " + run.dl_mode);
  data_options.compute_stats = !resume;
  TrainData data;
  if (!build_train_data(corpus, data_options, &data, &error)) return command_error("train", error);
  corpus = Corpus();  // the 20 fps copies are all we need
  if (resume) data.stats = stats;
  for (const std::string& w : data.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf(
      "data: %zu HQ + %zu LQ train sources (%d marked low, %d degraded copies, %d mirrored, %d D_l %s), %zu "
      "val "
      "clips\n",
      data.hq.size(), data.lq.size(), data.low_marked, data.degraded, data.mirrored, data.dl,
      dl_mode_name(data_options.dl_mode), data.val.size());
  std::printf("skeleton: %d joints; bone offsets differ from the reference's by at most %.4f cm%s%s\n",
              data.skeleton.num_joints(), data.max_offset_diff_cm,
              data.max_offset_diff_clip.empty() ? "" : " in ", data.max_offset_diff_clip.c_str());
  if (!resume) model_config.joints = data.skeleton.num_joints();
  if (model_config.joints != data.skeleton.num_joints()) {
    return command_error("train", "the checkpoint's model has " + std::to_string(model_config.joints) +
                                      " joints, the corpus " + std::to_string(data.skeleton.num_joints()));
  }

  // 3. trainer, sampler, val windows.
  Trainer trainer(model_config, config, data.skeleton, resume ? stats : data.stats);
  BatchSampler sampler(data, config, config.seed);
  if (resume) {
    if (!restore_checkpoint(checkpoint, &trainer, &sampler, &error)) return command_error("train", error);
    checkpoint = CheckpointFile();
    std::printf("resumed at step %lld of %lld\n", static_cast<long long>(trainer.step()),
                static_cast<long long>(trainer.total_steps()));
  } else {
    trainer.set_total_steps(run.mode == "steps" ? steps
                                                : 1000000);  // an --hours plan is fixed after the probe
  }
  const bool contacts = config.weights.foot > 0;
  const std::vector<Batch> val_batches = make_val_batches(data, config, run.val_windows, kValSeed, contacts);
  int64_t params = 0;
  for (const auto& p : trainer.model()->parameters()) params += p.numel();
  std::printf(
      "model: preset %s, variant %s, %.2fM parameters; batch %d (%d LQ), %zu val batches, %d threads\n",
      model_config.preset.c_str(), variant_name(model_config.variant), params / 1e6, config.batch,
      sampler.lq_per_batch(), val_batches.size(), torch::get_num_threads());

  LossLog log;
  if (!log.open(dir + "/losses.csv", resume ? trainer.step() : -1, &error))
    return command_error("train", error);
  auto choose_val_every = [&] {
    if (val_every > 0)
      run.val_every = val_every;
    else if (!resume || run.val_every <= 0)
      run.val_every = std::clamp<int64_t>(trainer.total_steps() / 20, 10, 1000);
  };
  if (run.planned) choose_val_every();

  g_signal = 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = isatty(fileno(stdout));

  const double run_start = now_s();
  const double wall_before = run.wall_s;
  auto wall = [&] { return wall_before + (now_s() - run_start); };
  auto info = [&] {
    nlohmann::json j = run.json();
    j["wall_s"] = wall();
    j["steps"] = trainer.step();
    j["data_summary"] = data.summary();
    j["corpus_root"] = run.root;
    return j;
  };
  auto save_all = [&](bool quiet) {
    run.wall_s = wall();
    std::string e;
    bool ok = save_checkpoint(checkpoint_path, trainer, sampler, run.json(), &e);
    if (!ok) std::fprintf(stderr, "\nmofa train: checkpoint failed: %s\n", e.c_str());
    if (!export_model(dir + "/model.mofa", trainer, info(), &e)) {
      std::fprintf(stderr, "\nmofa train: model export failed: %s\n", e.c_str());
      ok = false;
    }
    if (ok && !quiet && !tty)
      std::printf("checkpoint at step %lld\n", static_cast<long long>(trainer.step()));
    return ok;
  };

  LossValues train_sum;
  int64_t train_count = 0, steps_this_run = 0;
  StepTimer timer;
  double last_checkpoint = now_s(), last_draw = 0.0;
  int64_t last_row_step = log.rows().empty() ? -1 : log.rows().back().step;
  auto validate = [&] {
    LossRow row;
    row.step = trainer.step();
    row.samples = run.samples;
    row.wall_s = wall();
    row.lr = trainer.last_lr();
    row.train = train_count > 0 ? train_sum / static_cast<double>(train_count) : LossValues{};
    row.has_val = !val_batches.empty();
    if (row.has_val) row.val = trainer.evaluate(val_batches);
    run.last_val = losses_json(row.val);
    train_sum = LossValues{};
    train_count = 0;
    std::string e;
    if (!log.append(row, &e) || !write_loss_plot(dir + "/losses.png", log.rows(), &e)) {
      std::fprintf(stderr, "\nmofa train: %s\n", e.c_str());
    }
    last_row_step = row.step;
    if (!tty) {
      std::printf(
          "val step %lld: train %.4f val %.4f (rot %.4f traj %.4f vel %.4f acc %.4f joint %.5f foot %.4f)\n",
          static_cast<long long>(row.step), row.train.total, row.val.total, row.val.rot, row.val.traj,
          row.val.vel, row.val.acc, row.val.joint, row.val.foot);
    }
  };

  std::string stop_reason = "plan done";
  while (trainer.step() < trainer.total_steps()) {
    if (g_signal) {
      stop_reason = g_signal == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)";
      break;
    }
    const double t0 = now_s();
    const Batch b = sampler.next(trainer.step(), trainer.total_steps(), contacts);
    const LossValues v = trainer.train_step(b);
    const double dt = now_s() - t0;
    ++steps_this_run;
    // The first step of a process pays for allocations; keep it out of the speed.
    if (steps_this_run > 1) timer.add(dt);
    run.samples += config.batch;
    train_sum += v;
    ++train_count;

    if (!run.planned && steps_this_run >= kPlanProbeSteps) {
      // Budget left over the time a step takes, counting validation (a forward
      // pass is about a third of a step) and a little slack for checkpoints.
      run.s_per_step = timer.seconds_per_step();
      const int64_t guess_every = val_every > 0 ? val_every : 250;
      const double val_cost = val_batches.size() * run.s_per_step / 3.0 / guess_every;
      const double left = run.hours * 3600.0 - wall();
      const int64_t more = static_cast<int64_t>(0.97 * left / (run.s_per_step + val_cost));
      trainer.set_total_steps(std::max<int64_t>(trainer.step() + 1, trainer.step() + more));
      run.planned = true;
      choose_val_every();
      std::printf("%splan: %lld steps in %.2f h at %.3f s/step (%.1f samples/s)\n", tty ? "\r\033[K" : "",
                  static_cast<long long>(trainer.total_steps()), run.hours, run.s_per_step,
                  config.batch / run.s_per_step);
    }

    const double sps = timer.count() > 0 ? config.batch / timer.seconds_per_step() : 0.0;
    ProgressInfo p{trainer.step(),
                   trainer.total_steps(),
                   v.total,
                   sps,
                   run.planned && timer.count() > 0
                       ? (trainer.total_steps() - trainer.step()) * timer.seconds_per_step()
                       : -1.0,
                   trainer.last_lr()};
    if (tty) {
      if (now_s() - last_draw > 0.25 || trainer.step() == trainer.total_steps()) {
        std::printf("\r\033[K%s", progress_line(p, 20).c_str());
        std::fflush(stdout);
        last_draw = now_s();
      }
    } else if (trainer.step() % log_every == 0) {
      std::printf("%s\n", progress_line(p, 0).c_str());
      std::fflush(stdout);
    }

    if (run.planned && (trainer.step() % run.val_every == 0 || trainer.step() == trainer.total_steps()))
      validate();
    if (now_s() - last_checkpoint >= checkpoint_minutes * 60.0) {
      save_all(false);
      last_checkpoint = now_s();
    }
    if (run.mode == "hours" && wall() >= run.hours * 3600.0) {
      stop_reason = "--hours budget spent";
      break;
    }
  }
  if (tty) std::printf("\n");
  if (train_count > 0 && last_row_step != trainer.step()) validate();
  const bool saved = save_all(true);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  const double sps = timer.count() > 0 ? config.batch / timer.seconds_per_step() : 0.0;
  std::printf("%s at step %lld/%lld: %lld samples, %s of training, %.1f samples/s this run\n",
              stop_reason.c_str(), static_cast<long long>(trainer.step()),
              static_cast<long long>(trainer.total_steps()), static_cast<long long>(run.samples),
              format_duration(run.wall_s).c_str(), sps);
  std::printf("files: %s/%s %s/model.mofa %s/losses.csv %s/losses.png\n", dir.c_str(), kCheckpointName,
              dir.c_str(), dir.c_str(), dir.c_str());
  if (trainer.step() < trainer.total_steps())
    std::printf("continue with: mofa train --out %s --resume\n", dir.c_str());
  const nlohmann::json summary = {
      {"train", dir},           {"step", trainer.step()}, {"total_steps", trainer.total_steps()},
      {"samples", run.samples}, {"wall_s", run.wall_s},   {"samples_per_s", sps},
      {"stopped", stop_reason}, {"val", run.last_val}};
  std::printf("%s\n", summary.dump().c_str());
  return saved ? kExitOk : kExitError;
}

}  // namespace mofa::cli

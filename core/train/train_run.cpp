#include "train/train_run.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "clip/contacts.h"
#include "data/quality.h"
#include "train/batch.h"
#include "train/checkpoint.h"
#include "train/loss_log.h"
#include "model/trained_model.h"
#include "train/model_export.h"
#include "train/progress.h"
#include "train/train_data.h"
#include "train/trainer.h"

namespace mofa {
namespace {

constexpr int kPlanProbeSteps = 10;     // steps timed before an hours plan is fixed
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
  nlohmann::json j;
  for (int i = 0; i < kLossTerms; ++i) j[kLossTermNames[i]] = v.at(i);
  return j;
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
  bool lq_degraded = false;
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
      lq_degraded = d.at("lq_degraded").get<bool>();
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

// Restores the default handlers when the run ends, however it ends.
struct SignalScope {
  SignalScope() {
    g_signal = 0;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
  }
  ~SignalScope() {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
};

bool fail(std::string* error, const std::string& message) {
  *error = message;
  return false;
}

}  // namespace

bool run_training(const TrainRunOptions& o, Collective& world, std::string* error) try {
  const bool lead = world.rank() == 0;  // prints and writes the run folder
  const Shard shard{world.rank(), world.world()};
  const std::string& dir = o.dir;
  const std::string checkpoint_path = dir + "/" + kCheckpointName;

  // 1. configs: the options', or the checkpoint's.
  ModelConfig model_config = o.model_config;
  TrainConfig config = o.config;
  FeatureStats stats;
  RunState run;
  CheckpointFile checkpoint;
  if (o.resume) {
    if (!std::filesystem::exists(checkpoint_path))
      return fail(error, checkpoint_path + ": no checkpoint to resume");
    if (!read_checkpoint(checkpoint_path, &checkpoint, error, o.device) ||
        !checkpoint_configs(checkpoint.meta, &model_config, &config, &stats, error) ||
        !run.from_json(checkpoint.meta, error)) {
      return false;
    }
    // A budget spent before its plan's steps (the machine was busy): more
    // hours, the same steps and schedule.
    if (o.hours > 0) {
      if (run.mode != "hours")
        return fail(error, checkpoint_path + ": --hours extends an hours plan; this run's is steps");
      run.hours = run.wall_s / 3600.0 + o.hours;
    }
    // Data locations may move (a corpus unpacked elsewhere); the windows must not.
    if (o.root_given) run.root = o.root;
    if (o.quality_given) run.quality = o.quality;
  } else {
    if (std::filesystem::exists(checkpoint_path)) {
      return fail(error, dir + " already holds a run (" + kCheckpointName +
                             "); pass --resume or choose another --out");
    }
    run.mode = o.hours > 0 ? "hours" : "steps";
    run.hours = o.hours;
    run.planned = run.mode == "steps";
    run.root = o.root;
    run.quality = o.quality;
    run.lq_degraded = o.lq_degraded;
    run.dl_share = o.dl_share;
    run.dl_mode = o.dl_mode;
    run.mirror = o.mirror;
    run.val_windows = o.val_windows;
  }
  config.frames = std::min(config.frames, model_config.max_frames);
  if (config.batch < world.world()) {
    return fail(error, "batch " + std::to_string(config.batch) + " is smaller than the " +
                           std::to_string(world.world()) + " workers");
  }

  // 2. data.
  CorpusOptions corpus_opts;
  corpus_opts.root = run.root;
  if (o.use_cache) corpus_opts.cache_path = default_cache_path(run.root);
  Corpus corpus;
  CorpusLoadReport report;
  if (!load_corpus(corpus_opts, &corpus, error, &report)) return false;
  if (lead) {
    std::printf("corpus %s: %zu clips (%s, %.1f s)\n", corpus.root.c_str(), corpus.clips.size(),
                report.from_cache ? "from cache" : report.cache_status.c_str(), report.seconds);
  }
  if (!run.quality.empty()) {
    QualityManifest manifest;
    if (!load_quality_manifest(run.quality, &manifest, error)) return false;
    apply_quality(manifest, &corpus);
  }
  TrainDataOptions data_options;
  data_options.frames = config.frames;
  data_options.mirror = run.mirror;
  data_options.lq_degraded = run.lq_degraded;
  data_options.dl_share = run.dl_share;
  if (!parse_dl_mode(run.dl_mode, &data_options.dl_mode))
    return fail(error, "checkpoint: bad dl_mode " + run.dl_mode);
  data_options.compute_stats = !o.resume;
  TrainData data;
  if (!build_train_data(corpus, data_options, &data, error)) return false;
  corpus = Corpus();  // the 20 fps copies are all we need
  if (o.resume) data.stats = stats;
  if (lead) {
    for (const std::string& w : data.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    std::printf(
        "data: %zu HQ + %zu LQ train sources (%d marked low, %d degraded copies, %d mirrored, %d D_l %s), "
        "%zu "
        "val clips\n",
        data.hq.size(), data.lq.size(), data.low_marked, data.degraded, data.mirrored, data.dl,
        dl_mode_name(data_options.dl_mode), data.val.size());
    std::printf("skeleton: %d joints; bone offsets differ from the reference's by at most %.4f cm%s%s\n",
                data.skeleton.num_joints(), data.max_offset_diff_cm,
                data.max_offset_diff_clip.empty() ? "" : " in ", data.max_offset_diff_clip.c_str());
  }
  TrainedModel init;
  if (!o.resume && !o.init.empty()) {
    if (!load_trained_model(o.init, &init, error)) return false;
    std::string why;
    if (!same_joints(init.skeleton, data.skeleton, &why)) return fail(error, o.init + ": " + why);
    model_config = init.config;
    data.stats = init.stats;  // the model's inputs and outputs keep their scale
    if (config.weights.contact > 0 && model_config.contact_joints == 0)
      return fail(error, o.init + ": has no contact head for --weights contact");
  } else if (!o.resume) {
    model_config.joints = data.skeleton.num_joints();
    // The contact head exists when its loss trains it; one channel per foot joint.
    model_config.contact_joints =
        config.weights.contact > 0 ? static_cast<int>(contact_channel_joints(data.skeleton).size()) : 0;
  }
  if (!o.resume && config.partial_keys > 0) model_config.key_joints = true;
  if (model_config.joints != data.skeleton.num_joints()) {
    return fail(error, "the checkpoint's model has " + std::to_string(model_config.joints) +
                           " joints, the corpus " + std::to_string(data.skeleton.num_joints()));
  }

  // 3. trainer, sampler, val windows. Every worker holds the same sampler
  // and the same weights; each computes its shard of every batch.
  Trainer trainer(model_config, config, data.skeleton, o.resume ? stats : data.stats, o.device);
  if (init.model && !trainer.start_from(init.model, error)) return fail(error, o.init + ": " + *error);
  init = TrainedModel();
  BatchSampler sampler(data, config, config.seed);
  if (o.resume) {
    if (!restore_checkpoint(checkpoint, &trainer, &sampler, error)) return false;
    checkpoint = CheckpointFile();
    if (lead) {
      std::printf("resumed at step %lld of %lld\n", static_cast<long long>(trainer.step()),
                  static_cast<long long>(trainer.total_steps()));
    }
  } else {
    trainer.set_total_steps(run.mode == "steps" ? o.steps
                                                : 1000000);  // an hours plan is fixed after the probe
  }
  const bool contacts = config.weights.foot > 0 || config.weights.contact > 0;
  const std::vector<Batch> val_batches =
      make_val_batches(data, config, run.val_windows, kValSeed, contacts, shard);
  const int64_t params = parameter_count(trainer.model());
  if (lead) {
    std::printf(
        "model: preset %s, variant %s, %.2fM parameters; batch %d (%d LQ), %zu val batches; %d worker%s x %d "
        "thread%s on %s\n",
        model_config.preset.c_str(), variant_name(model_config.variant), params / 1e6, config.batch,
        sampler.lq_per_batch(), val_batches.size(), world.world(), world.world() == 1 ? "" : "s",
        torch::get_num_threads(), torch::get_num_threads() == 1 ? "" : "s", o.device.str().c_str());
  }

  LossLog log;
  if (lead && !log.open(dir + "/losses.csv", o.resume ? trainer.step() : -1, error)) return false;
  auto choose_val_every = [&] {
    if (o.val_every > 0)
      run.val_every = o.val_every;
    else if (!o.resume || run.val_every <= 0)
      run.val_every = std::clamp<int64_t>(trainer.total_steps() / 20, 10, 1000);
  };
  if (run.planned) choose_val_every();

  SignalScope signals;
  const bool tty = lead && isatty(fileno(stdout));

  const double run_start = now_s();
  const double wall_before = run.wall_s;
  auto wall = [&] { return wall_before + (now_s() - run_start); };
  auto info = [&] {
    nlohmann::json j = run.json();
    j["wall_s"] = wall();
    j["steps"] = trainer.step();
    j["data_summary"] = data.summary();
    j["corpus_root"] = run.root;
    j["workers"] = world.world();
    return j;
  };
  auto save_all = [&](bool quiet) {
    run.wall_s = wall();
    if (!lead) return true;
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
  int64_t last_row_step = !lead || log.rows().empty() ? -1 : log.rows().back().step;
  auto validate = [&] {
    LossRow row;
    row.step = trainer.step();
    row.samples = run.samples;
    row.wall_s = wall();
    row.lr = trainer.last_lr();
    row.train = train_count > 0 ? train_sum / static_cast<double>(train_count) : LossValues{};
    row.has_val = !val_batches.empty();
    if (row.has_val) row.val = trainer.evaluate(val_batches, &world);
    run.last_val = losses_json(row.val);
    train_sum = LossValues{};
    train_count = 0;
    last_row_step = row.step;
    if (!lead) return;
    std::string e;
    if (!log.append(row, &e) || !write_loss_plot(dir + "/losses.png", log.rows(), &e)) {
      std::fprintf(stderr, "\nmofa train: %s\n", e.c_str());
    }
    if (!tty) {
      std::printf(
          "val step %lld: train %.4f val %.4f (rot %.4f traj %.4f vel %.4f acc %.4f joint %.5f foot %.4f "
          "gpos "
          "%.2f gvel %.4f contact %.4f)\n",
          static_cast<long long>(row.step), row.train.total, row.val.total, row.val.rot, row.val.traj,
          row.val.vel, row.val.acc, row.val.joint, row.val.foot, row.val.gpos, row.val.gvel, row.val.contact);
    }
  };

  std::string stop_reason = "plan done";
  while (trainer.step() < trainer.total_steps()) {
    const double t0 = now_s();
    const Batch b = sampler.next(trainer.step(), trainer.total_steps(), contacts, shard);
    // The workers stop together: a signal or the spent budget on any of
    // them ends the run after this step on all of them.
    const bool spent = run.mode == "hours" && wall() >= run.hours * 3600.0;
    // Summed over the workers: 1 for each signalled one, 1/1024 for each
    // whose budget is spent (at most 1000 workers: those never add up to 1).
    float vote = g_signal ? 1.0f : spent ? 1.0f / 1024 : 0.0f;
    const int local_signal = g_signal;
    const LossValues v = trainer.train_step(b, &world, &vote);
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
      // Every worker must plan the same number of steps: they agree on the
      // slowest speed and the latest clock.
      torch::Tensor clocks = torch::zeros({2, world.world()}, torch::kFloat64);  // (2,N): s/step, wall
      clocks[0][world.rank()] = timer.seconds_per_step();
      clocks[1][world.rank()] = wall();
      world.sum({clocks});
      run.s_per_step = clocks[0].max().item<double>();
      const int64_t guess_every = o.val_every > 0 ? o.val_every : 250;
      const double val_cost = val_batches.size() * run.s_per_step / 3.0 / guess_every;
      const double left = run.hours * 3600.0 - clocks[1].max().item<double>();
      const int64_t more = static_cast<int64_t>(0.97 * left / (run.s_per_step + val_cost));
      trainer.set_total_steps(std::max<int64_t>(trainer.step() + 1, trainer.step() + more));
      run.planned = true;
      choose_val_every();
      if (lead) {
        std::printf("%splan: %lld steps in %.2f h at %.3f s/step (%.1f samples/s)\n", tty ? "\r\033[K" : "",
                    static_cast<long long>(trainer.total_steps()), run.hours, run.s_per_step,
                    config.batch / run.s_per_step);
      }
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
    } else if (lead && trainer.step() % o.log_every == 0) {
      std::printf("%s\n", progress_line(p, 0).c_str());
      std::fflush(stdout);
    }

    if (run.planned && (trainer.step() % run.val_every == 0 || trainer.step() == trainer.total_steps()))
      validate();
    if (now_s() - last_checkpoint >= o.checkpoint_minutes * 60.0) {
      save_all(false);
      last_checkpoint = now_s();
    }
    if (vote >= 1.0f) {
      const int sig = local_signal ? local_signal : g_signal ? g_signal : SIGINT;
      stop_reason = sig == SIGTERM ? "terminated (SIGTERM)" : "interrupted (SIGINT)";
      break;
    }
    if (vote > 0.0f) {
      stop_reason = "hours budget spent";
      break;
    }
  }
  if (tty) std::printf("\n");
  if (train_count > 0 && last_row_step != trainer.step()) validate();
  const bool saved = save_all(true);
  if (!saved) return fail(error, "the run's final checkpoint or model could not be written (above)");
  if (!lead) return true;

  const double sps = timer.count() > 0 ? config.batch / timer.seconds_per_step() : 0.0;
  std::printf("%s at step %lld/%lld: %lld samples, %s of training, %.1f samples/s this run\n",
              stop_reason.c_str(), static_cast<long long>(trainer.step()),
              static_cast<long long>(trainer.total_steps()), static_cast<long long>(run.samples),
              format_duration(run.wall_s).c_str(), sps);
  std::printf("files: %s/%s %s/model.mofa %s/losses.csv %s/losses.png\n", dir.c_str(), kCheckpointName,
              dir.c_str(), dir.c_str(), dir.c_str());
  if (trainer.step() < trainer.total_steps())
    std::printf("continue with: mofa train --out %s --resume\n", dir.c_str());
  const nlohmann::json summary = {{"train", dir},
                                  {"step", trainer.step()},
                                  {"total_steps", trainer.total_steps()},
                                  {"samples", run.samples},
                                  {"wall_s", run.wall_s},
                                  {"samples_per_s", sps},
                                  {"workers", world.world()},
                                  {"stopped", stop_reason},
                                  {"val", run.last_val}};
  std::printf("%s\n", summary.dump().c_str());
  return true;
} catch (const CollectiveError& e) {
  // A lost worker: stop without saving; the last checkpoint stays whole.
  return fail(error, std::string(e.what()) + "; the last checkpoint in " + o.dir + " is intact");
}

}  // namespace mofa

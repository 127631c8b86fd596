// mofa train: the options of a training run; the run itself is
// core/train/train_run (every worker runs it), the workers cli/workers.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "args.h"
#include "commands.h"
#include "corpus_args.h"
#include "model/model_config.h"
#include "train/train_data.h"
#include "train/train_run.h"
#include "workers.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa train --out DIR (--hours H | --steps N) [options]\n"
    "  --out DIR               run folder: checkpoint.pt, model.mofa, losses.csv, losses.png\n"
    "  --hours H | --steps N   budget: wall-clock hours (steps planned from the measured speed)\n"
    "                          or a fixed step count; the curriculum and OneCycleLR span it\n"
    "  --resume                continue DIR's checkpoint (its configs and plan; data flags may be given "
    "again;\n"
    "                          --hours H gives an hours plan H more hours, its steps and schedule kept)\n"
    "  --preset cpu|paper      model size (default cpu)      --variant NAME  "
    "mofa|base|fusion|no-cim|no-lmrs|no-tami\n"
    "  --size FIELDS           over the preset, any of d_model=D,heads=H,lmrs_blocks=L,cim_layers=C,\n"
    "                          tami_layers=T,ffn_mult=F (the sizing study, docs/results.md)\n"
    "  --batch B (64)  --lr LR (1e-4, OneCycle max)  --seed S (0)  --ema-decay D (0.999)\n"
    "  --init MODEL.mofa       fine-tune: start from a model's weights, config and statistics\n"
    "  --drawn W (0.5)         weight of drawn-path conditions beside dense .3 ground .15 facing .15 sparse .25 none .15\n"
    "  --partial-keys P (0.25) share of samples whose keys hold one body part (arms, legs, ...)\n"
    "  --weights rot=1,traj=1,vel=1,acc=1,joint=1,foot=0,gpos=0,gvel=0,contact=0   loss weights (any "
    "subset)\n"
    "  --quality MANIFEST      quality marks (QADT); --lq-ratio R (0.25) of each batch from the LQ pool\n"
    "  --lq-degraded on|off    degraded copies of HQ clips in the LQ pool (default off; docs/results.md)\n"
    "  --dl-share F --dl-mode drop|high|low   QADT study: a share F of the HQ train clips get degraded\n"
    "                          roots and are dropped, kept as high quality or marked low (default low)\n"
    "  --no-mirror             no mirrored copies of the train clips\n"
    "  --root DIR  --no-cache  corpus (default $MOFA_DATA_ROOT or data/bandai-namco-motion)\n"
    "  --dropout P             model dropout (default: the preset's)\n"
    "  --bf16                  forward pass under autocast to bfloat16 (fp32 weights, losses, AdamW)\n"
    "  --threads N             LibTorch threads (default: all cores; 1 per worker with --nproc)\n"
    "  --device cpu|cuda       where the model trains (default cpu)\n"
    "  --checkpoint-minutes M (10)  --val-every N (steps; default plan/20)  --val-windows N (256)\n"
    "  --log-every N (50)      progress line interval when stdout is not a terminal\n"
    "data parallel (docs/training.md):\n";

}  // namespace

int cmd_train(const Argv& argv) {
  std::set<std::string> valued = {
      "out",         "hours",       "steps",     "preset",  "variant", "batch",
      "lr",          "seed",        "ema-decay", "weights", "quality", "lq-ratio",
      "lq-degraded", "dl-share",    "dl-mode",   "root",    "threads", "checkpoint-minutes",
      "val-every",   "val-windows", "log-every", "dropout", "device",  "size",
      "init",        "partial-keys", "drawn"};
  valued.insert(kWorldOptions.begin(), kWorldOptions.end());
  Args args(argv, valued, {"resume", "no-mirror", "no-cache", "bf16"});
  if (args.help()) return std::printf("%s%s", kUsage, kWorldUsage), kExitOk;
  // Progress and val lines should reach a log file as they happen.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  double hours = 0, lr = 1e-4, lq_ratio = 0.25, dl_share = 0, checkpoint_minutes = 10, ema_decay = 0.999,
         dropout = 0, partial_keys = 0.25, drawn = 0.5;
  long steps = 0, batch = 64, seed = 0, threads = 0, val_every = 0, val_windows = 256, log_every = 50;
  if (!args.ok() || !args.get_double("hours", 0, &hours) || !args.get_int("steps", 0, &steps) ||
      !args.get_int("batch", 64, &batch) || !args.get_double("lr", 1e-4, &lr) ||
      !args.get_int("seed", 0, &seed) || !args.get_double("ema-decay", 0.999, &ema_decay) ||
      !args.get_double("lq-ratio", 0.25, &lq_ratio) || !args.get_double("dl-share", 0, &dl_share) ||
      !args.get_int("threads", 0, &threads) ||
      !args.get_double("checkpoint-minutes", 10, &checkpoint_minutes) ||
      !args.get_int("val-every", 0, &val_every) || !args.get_int("val-windows", 256, &val_windows) ||
      !args.get_int("log-every", 50, &log_every) || !args.get_double("dropout", 0, &dropout) ||
      !args.get_double("partial-keys", 0.25, &partial_keys) || !args.get_double("drawn", 0.5, &drawn)) {
    return usage_error(kUsage, args.error());
  }
  if (!args.positional().empty()) return usage_error(kUsage, "unexpected argument " + args.positional()[0]);
  if (!args.has("out")) return usage_error(kUsage, "--out DIR is required");
  WorldArgs world_args;
  std::string error;
  if (!parse_world_args(args, &world_args, &error)) return usage_error(kUsage, error);
  TrainRunOptions o;
  o.dir = args.get("out");
  o.resume = args.has("resume");
  if (!o.resume && (args.has("hours") == args.has("steps")))
    return usage_error(kUsage, "give --hours H or --steps N");
  if (args.has("hours") && args.has("steps"))
    return usage_error(kUsage, "--hours and --steps exclude each other");
  if ((args.has("hours") && !(hours > 0)) || (args.has("steps") && steps < 1) || batch < 1 || !(lr > 0) ||
      seed < 0 || threads < 0 || !(checkpoint_minutes > 0) || val_every < 0 || val_windows < 0 ||
      log_every < 1 || !(lq_ratio >= 0 && lq_ratio <= 1) || !(dl_share >= 0 && dl_share < 1) ||
      !(ema_decay >= 0 && ema_decay < 1) || !(dropout >= 0 && dropout < 1) ||
      !(partial_keys >= 0 && partial_keys <= 1) || !(drawn >= 0 && drawn <= 100)) {
    return usage_error(kUsage, "bad option value");
  }
  if (args.has("lq-degraded")) {
    const std::string v = args.get("lq-degraded");
    if (v != "on" && v != "off") return usage_error(kUsage, "--lq-degraded takes on or off");
    o.lq_degraded = v == "on";
  }
  TrainDataOptions::DlMode dl_mode;
  if (!parse_dl_mode(args.get("dl-mode", "low"), &dl_mode))
    return usage_error(kUsage, "--dl-mode takes drop, high or low");
  const std::string device = args.get("device", "cpu");
  if (device == "cuda") {
    if (!torch::cuda::is_available())
      return command_error("train", "--device cuda: this LibTorch has no CUDA, or no GPU is visible");
    o.device = torch::kCUDA;
  } else if (device != "cpu") {
    return usage_error(kUsage, "--device takes cpu or cuda");
  }

  std::error_code ec;
  std::filesystem::create_directories(o.dir, ec);
  if (ec) return command_error("train", o.dir + ": " + ec.message());
  if (o.resume) {
    for (const char* k : {"preset", "variant", "batch", "lr", "seed", "ema-decay", "weights", "lq-ratio",
                          "steps", "dropout", "bf16", "size", "init", "partial-keys", "drawn"}) {
      if (args.has(k) && world_args.world.world == 1)  // once: by the launcher, not by each worker
        std::fprintf(stderr, "mofa train: --resume keeps the checkpoint's settings; --%s ignored\n", k);
    }
  } else {
    const std::string preset = args.get("preset", "cpu");
    if (!model_preset(preset, &o.model_config)) return usage_error(kUsage, "unknown preset '" + preset + "'");
    if (args.has("variant") && !parse_variant(args.get("variant"), &o.model_config.variant))
      return usage_error(kUsage, "unknown variant '" + args.get("variant") + "'");
    if (args.has("size") && !apply_model_size(args.get("size"), &o.model_config, &error))
      return usage_error(kUsage, error);
    if (args.has("dropout")) o.model_config.dropout = static_cast<float>(dropout);
    o.config.batch = static_cast<int>(batch);
    o.config.lr_max = lr;
    o.config.seed = static_cast<uint64_t>(seed);
    o.config.ema_decay = ema_decay;
    o.config.lq_ratio = static_cast<float>(lq_ratio);
    o.config.bf16 = args.has("bf16");
    o.config.partial_keys = static_cast<float>(partial_keys);
    o.config.traj_mask.drawn = static_cast<float>(drawn);
    o.init = args.get("init", "");
    if (!o.init.empty() && (args.has("preset") || args.has("variant") || args.has("size")))
      return usage_error(kUsage, "--init takes the model's own size; --preset, --variant and --size do not apply");
    if (args.has("weights") && !parse_loss_weights(args.get("weights"), &o.config.weights, &error))
      return usage_error(kUsage, error);
    o.steps = steps;
  }
  o.hours = args.has("hours") ? hours : 0.0;
  o.root = args.get("root", default_corpus_root());
  o.root_given = args.has("root");
  o.quality = args.get("quality", "");
  o.quality_given = args.has("quality");
  o.use_cache = !args.has("no-cache");
  o.dl_share = dl_share;
  o.dl_mode = dl_mode_name(dl_mode);
  o.mirror = !args.has("no-mirror");
  o.val_windows = static_cast<int>(val_windows);
  o.checkpoint_minutes = checkpoint_minutes;
  o.val_every = val_every;
  o.log_every = log_every;

  if (world_args.nproc > 1) return launch_workers({"train"}, argv, world_args.nproc, o.dir);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(threads > 0 ? static_cast<int>(threads) : world_args.parallel() ? 1 : cores);
  std::unique_ptr<Collective> world = Collective::join(world_args.world, &error);
  if (!world) return command_error("train", error);
  if (!run_training(o, *world, &error)) return command_error("train", error);
  return kExitOk;
}

}  // namespace mofa::cli

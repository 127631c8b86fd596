// One training run, from the corpus to the run folder: the loop every
// worker of `mofa train` runs (cli/cmd_train.cpp only parses options).
//
//   1. configs: the options', or on resume the checkpoint's
//   2. data: corpus -> TrainData (20 fps, split, mirrored, QADT pools, stats)
//   3. the loop: the global batch's shard, step, progress line, val rows,
//      checkpoints
//   4. the end (plan done, hours spent, SIGINT/SIGTERM on any worker):
//      checkpoint + model, all workers at the same step
//
// Files in dir (rank 0 writes them): checkpoint.pt (resume state, for any
// number of workers), model.mofa (EMA weights, exported with every
// checkpoint), losses.csv and losses.png. Every worker must see the corpus
// and, to resume, the checkpoint at the same paths.
#pragma once

#include <cstdint>
#include <string>

#include "model/model_config.h"
#include "train/collective.h"
#include "train/train_config.h"

namespace mofa {

struct TrainRunOptions {
  std::string dir;
  bool resume = false;

  // A new run's settings (a resumed run keeps its checkpoint's).
  ModelConfig model_config;
  // Fine-tune: a new run starts from this model file's weights, config and
  // feature statistics (model_config is then ignored, except that partial
  // keys give its keyframe encoder a mask per joint: Trainer::start_from).
  std::string init;
  TrainConfig config;
  // > 0: a wall-clock budget, steps planned from the measured speed; on
  // resume, that many more hours for the same plan.
  double hours = 0.0;
  int64_t steps = 0;   // else a fixed step count
  std::string quality;
  bool lq_degraded = false;
  double dl_share = 0.0;
  std::string dl_mode = "low";
  bool mirror = true;
  int val_windows = 256;

  // Data locations: a resumed run takes these when set (a corpus unpacked
  // elsewhere), else the checkpoint's.
  std::string root;
  bool root_given = false, quality_given = false;
  bool use_cache = true;

  double checkpoint_minutes = 10.0;
  int64_t val_every = 0;   // steps; 0: plan/20
  int64_t log_every = 50;  // progress line interval when stdout is not a terminal
  torch::Device device = torch::kCPU;
};

// Runs to the end of the plan, the hours budget or a signal. Rank 0 prints
// progress and the last line's JSON summary. False with *error (a bad
// checkpoint or corpus, a lost worker, a failed final save).
bool run_training(const TrainRunOptions& options, Collective& world, std::string* error);

constexpr const char* kCheckpointName = "checkpoint.pt";

}  // namespace mofa

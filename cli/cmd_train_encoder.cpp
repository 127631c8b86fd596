// mofa train-encoder: train the frozen motion encoder FID uses
// (train/encoder_train.h) on the corpus' train side, validated on its val side.
#include <ATen/Parallel.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "args.h"
#include "commands.h"
#include "corpus_args.h"
#include "train/encoder_train.h"
#include "train/train_data.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa train-encoder --out FILE.mofa [--steps N (2000)] [--batch B (64)] [--lr LR (3e-4)]\n"
    "                          [--seed S (0)] [--threads N (1)] [--root DIR] [--no-cache]\n"
    "  Self-supervised InfoNCE training of the FID motion encoder (two views of a window:\n"
    "  temporal masking and Gaussian noise). Writes FILE every 250 steps and at the end;\n"
    "  the shipped one is assets/models/motion-encoder.mofa.\n";

}  // namespace

int cmd_train_encoder(const Argv& argv) {
  Args args(argv, {"out", "steps", "batch", "lr", "seed", "threads", "root"}, {"no-cache"});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  if (!args.ok()) return usage_error(kUsage, args.error());
  if (!args.positional().empty())
    return usage_error(kUsage, "unexpected argument '" + args.positional()[0] + "'");
  if (!args.has("out")) return usage_error(kUsage, "--out FILE.mofa is required");
  EncoderTrainOptions o;
  long steps = o.steps, batch = o.batch, seed = 0, threads = 1;
  double lr = o.lr;
  if (!args.get_int("steps", o.steps, &steps) || !args.get_int("batch", o.batch, &batch) ||
      !args.get_double("lr", o.lr, &lr) || !args.get_int("seed", 0, &seed) ||
      !args.get_int("threads", 1, &threads))
    return usage_error(kUsage, args.error());
  if (steps < 1 || batch < 2 || !(lr > 0) || seed < 0 || threads < 1)
    return usage_error(kUsage, "bad option value");
  o.steps = static_cast<int>(steps);
  o.batch = static_cast<int>(batch);
  o.lr = lr;
  o.seed = static_cast<uint64_t>(seed);
  at::set_num_threads(static_cast<int>(threads));
  std::setvbuf(stdout, nullptr, _IOLBF, 0);

  Corpus corpus;
  std::string error;
  if (!load_corpus(corpus_options(args), &corpus, &error, nullptr))
    return command_error("train-encoder", error);
  TrainData data;
  if (!build_train_data(corpus, TrainDataOptions{}, &data, &error))
    return command_error("train-encoder", error);
  corpus = Corpus();
  EncoderConfig config;
  config.joints = data.skeleton.num_joints();
  std::printf("train-encoder: %zu train sources, %zu val clips, %d steps of %d windows, %d threads\n",
              data.hq.size(), data.val.size(), o.steps, o.batch, at::get_num_threads());

  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const EncoderTrainProgress& p) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (p.step % 50 == 0 || p.val_top1 >= 0)
      std::printf("step %d/%d loss %.4f %.1f s ETA %.0f s%s\n", p.step, p.steps, p.loss, s,
                  s / p.step * (p.steps - p.step),
                  p.val_top1 >= 0 ? (" val top-1 " + std::to_string(p.val_top1)).c_str() : "");
    return true;
  };
  const std::string out = args.get("out");
  if (!train_motion_encoder(data, config, o, out, 250, progress, &error))
    return command_error("train-encoder", error);
  std::printf("wrote %s (%.0f s)\n", out.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return kExitOk;
}

}  // namespace mofa::cli

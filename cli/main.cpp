// mofa: the command-line face of MoFA Studio.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "args.h"
#include "commands.h"
#include "model/runtime.h"

namespace {

struct Entry {
  const char* name;
  const char* summary;
  int (*run)(const mofa::cli::Argv&);
};

const Entry kCommands[] = {
    {"bvh", "check and convert BVH files", mofa::cli::cmd_bvh},
    {"data", "inspect the motion corpus", mofa::cli::cmd_data},
    {"sample", "generate a clip from keyframes and a path", mofa::cli::cmd_sample},
    {"export", "export a project's clip as glTF or BVH", mofa::cli::cmd_export},
    {"retarget", "play a clip on another skeleton (BVH rig)", mofa::cli::cmd_retarget},
    {"train", "train a model (checkpoints, resume, loss curves)", mofa::cli::cmd_train},
    {"train-encoder", "train the FID motion encoder", mofa::cli::cmd_train_encoder},
    {"eval", "metrics of a model or the interp baseline on held-out clips", mofa::cli::cmd_eval},
    {"eval-report", "tables and plots of several eval results side by side", mofa::cli::cmd_eval_report},
    {"eval-drawn", "the model on the editor's drawn paths: stance, sliding, stops, an arm key", mofa::cli::cmd_eval_drawn},
    {"bench", "benchmarks (JSON on the last stdout line)", mofa::cli::cmd_bench},
};

void print_help(FILE* out) {
  std::fprintf(out, "usage: mofa <command> [args] (mofa <command> --help for more)\n\ncommands:\n");
  for (const Entry& e : kCommands) std::fprintf(out, "  %-8s %s\n", e.name, e.summary);
}

}  // namespace

int main(int argc, char** argv) {
  // libgomp reads OMP_WAIT_POLICY once, before main; idle workers that spin
  // steal the cores the UI and the sampler thread need. So when the caller did
  // not choose a policy, choose PASSIVE and start again with it in place.
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: run as we are
  }
  mofa::setup_runtime();
  if (argc < 2) {
    print_help(stderr);
    return mofa::cli::kExitUsage;
  }
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_help(stdout);
    return mofa::cli::kExitOk;
  }
  for (const Entry& e : kCommands) {
    if (std::strcmp(argv[1], e.name) != 0) continue;
    try {
      return e.run(mofa::cli::Argv(argv + 2, argv + argc));
    } catch (const std::exception& ex) {
      // Commands report their own errors; this is the last line of defence.
      std::fprintf(stderr, "mofa %s: error: %s\n", e.name, ex.what());
      return mofa::cli::kExitError;
    }
  }
  std::fprintf(stderr, "mofa: unknown command '%s'\n", argv[1]);
  print_help(stderr);
  return mofa::cli::kExitUsage;
}

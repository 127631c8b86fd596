// mofa bench ...: speed figures, one JSON object on the last stdout line.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "args.h"
#include "commands.h"
#include "corpus_args.h"

namespace mofa::cli {
namespace {

const char kDataUsage[] =
    "usage: mofa bench data [--root DIR] [--threads N] [--repeats R]\n"
    "  Cold: parse every BVH under the root (no cache). Warm: load from the cache\n"
    "  written by the cold run (best of R, default 3). JSON: cold_s, warm_s, ...\n";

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
  // A private cache file, so the benchmark neither trusts nor clobbers the user's.
  options.cache_path = options.cache_path + ".bench";
  std::error_code ec;
  std::filesystem::remove(options.cache_path, ec);

  Corpus corpus;
  CorpusLoadReport cold, warm;
  std::string error;
  if (!load_corpus(options, &corpus, &error, &cold)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  std::printf("cold: %zu clips in %.3f s (%s)\n", corpus.clips.size(), cold.seconds, cold.cache_status.c_str());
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
  std::filesystem::remove(options.cache_path, ec);
  long frames = 0;
  for (const Clip& c : corpus.clips) frames += c.num_frames;
  const nlohmann::json j = {{"bench", "data"},
                            {"clips", corpus.clips.size()},
                            {"frames", frames},
                            {"threads", threads ? threads : static_cast<long>(std::thread::hardware_concurrency())},
                            {"cold_s", cold.seconds},
                            {"warm_s", best_warm}};
  std::printf("%s\n", j.dump().c_str());
  return kExitOk;
}

}  // namespace

int cmd_bench(const Argv& argv) {
  const char kTop[] = "usage: mofa bench <data> ...  (mofa bench data --help)\n";
  if (argv.empty()) return usage_error(kTop, "missing benchmark name");
  if (argv[0] == "--help" || argv[0] == "-h") return std::printf("%s%s", kTop, kDataUsage), kExitOk;
  if (argv[0] == "data") return bench_data(Argv(argv.begin() + 1, argv.end()));
  return usage_error(kTop, "unknown benchmark '" + argv[0] + "'");
}

}  // namespace mofa::cli

// mofa bench ...: speed figures, one JSON object on the last stdout line.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>
#include <unistd.h>

#include "args.h"
#include "commands.h"
#include "corpus_args.h"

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
  const std::string cmd = "MOFA_CACHE_DIR='" + cache_dir + "' '" + self + "' data stats --json --root '" + root + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1.0;
  std::string out;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  if (pclose(p) != 0) return -1.0;
  const size_t start = out.rfind('\n', out.size() >= 2 ? out.size() - 2 : 0);
  const nlohmann::json j = nlohmann::json::parse(out.substr(start == std::string::npos ? 0 : start + 1), nullptr, false);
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
  // default_cache_path names the file after the root; point the child at
  // the same file name inside our folder.
  std::filesystem::rename(options.cache_path, cache_dir / std::filesystem::path(default_cache_path(options.root)).filename(),
                          ec);
  const double fresh = ec ? -1.0 : new_process_load_s(options.root, cache_dir.string());
  std::filesystem::remove_all(cache_dir, ec);
  long frames = 0;
  for (const Clip& c : corpus.clips) frames += c.num_frames;
  const nlohmann::json j = {{"bench", "data"},
                            {"clips", corpus.clips.size()},
                            {"frames", frames},
                            {"threads", threads ? threads : static_cast<long>(std::thread::hardware_concurrency())},
                            {"cold_s", cold.seconds},
                            {"warm_s", best_warm},
                            {"warm_new_process_s", fresh}};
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

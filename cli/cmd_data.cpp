// mofa data stats: what the corpus holds; mofa data split: which clips are held out.
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "corpus_args.h"
#include "data/quality.h"
#include "data/split.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa data stats [--root DIR] [--quality MANIFEST.json] [--no-cache] [--json]\n"
    "  Clips, frames (at the files' own rate), hours, per content and style label,\n"
    "  train/val split and quality marks. --json: the last stdout line is one JSON object.\n";

struct Tally {
  long clips = 0, frames = 0;
  double seconds = 0.0;
  void add(const Clip& c) {
    ++clips;
    frames += c.num_frames;
    seconds += c.num_frames / c.fps;
  }
  nlohmann::json json() const { return {{"clips", clips}, {"frames", frames}, {"hours", seconds / 3600.0}}; }
};

void print_table(const char* title, const std::map<std::string, Tally>& rows) {
  std::printf("\n%-40s %7s %9s %7s\n", title, "clips", "frames", "hours");
  for (const auto& [name, t] : rows)
    std::printf("%-40s %7ld %9ld %7.3f\n", name.empty() ? "(none)" : name.c_str(), t.clips, t.frames,
                t.seconds / 3600.0);
}

int stats(const Argv& argv) {
  Args args(argv, {"root", "quality"}, {"json", "no-cache"});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  if (!args.ok()) return usage_error(kUsage, args.error());
  if (!args.positional().empty()) return usage_error(kUsage, "unexpected argument " + args.positional()[0]);

  QualityManifest manifest;
  std::string error;
  if (args.has("quality") && !load_quality_manifest(args.get("quality"), &manifest, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  Corpus corpus;
  CorpusLoadReport report;
  if (!load_corpus(corpus_options(args), &corpus, &error, &report)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  apply_quality(manifest, &corpus);
  for (const std::string& w : corpus.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

  Tally total;
  std::map<std::string, Tally> by_content, by_style, by_split, by_quality;
  for (size_t i = 0; i < corpus.clips.size(); ++i) {
    const Clip& c = corpus.clips[i];
    const ClipInfo& info = corpus.infos[i];
    total.add(c);
    by_content[info.content].add(c);
    by_style[info.style].add(c);
    by_split[split_name(split_of(info.path))].add(c);
    by_quality[quality_name(info.quality)].add(c);
  }
  std::printf("corpus %s (%s, %.2f s)\n", corpus.root.c_str(),
              report.from_cache ? "from cache" : report.cache_status.c_str(), report.seconds);
  std::printf("%ld clips, %ld frames, %.3f hours, %zu files skipped\n", total.clips, total.frames,
              total.seconds / 3600.0, corpus.warnings.size());
  print_table("content", by_content);
  print_table("style", by_style);
  print_table("split", by_split);
  print_table("quality", by_quality);

  if (args.has("json")) {
    nlohmann::json j = total.json();
    j["skipped"] = corpus.warnings.size();
    j["from_cache"] = report.from_cache;
    j["load_s"] = report.seconds;
    const std::pair<const char*, const std::map<std::string, Tally>*> tables[] = {
        {"by_content", &by_content}, {"by_style", &by_style}, {"by_split", &by_split}, {"by_quality", &by_quality}};
    for (const auto& [key, rows] : tables) {
      nlohmann::json& o = j[key] = nlohmann::json::object();
      for (const auto& [name, t] : *rows) o[name] = t.json();
    }
    std::printf("%s\n", j.dump().c_str());
  }
  return kExitOk;
}

const char kSplitUsage[] =
    "usage: mofa data split [--root DIR] [--no-cache] [--set val|train]\n"
    "  The corpus clips on one side of the frozen train/validation split (default\n"
    "  val: the clips training never sees), one path a line, absolute.\n";

int split(const Argv& argv) {
  Args args(argv, {"root", "set"}, {"no-cache"});
  if (args.help()) return std::printf("%s", kSplitUsage), kExitOk;
  if (!args.ok()) return usage_error(kSplitUsage, args.error());
  const std::string set = args.get("set", "val");
  if (set != "val" && set != "train") return usage_error(kSplitUsage, "--set is val or train");
  Corpus corpus;
  std::string error;
  if (!load_corpus(corpus_options(args), &corpus, &error, nullptr)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  const Split want = set == "val" ? Split::kVal : Split::kTrain;
  for (const ClipInfo& info : corpus.infos) {
    if (split_of(info.path) == want) std::printf("%s/%s\n", corpus.root.c_str(), info.path.c_str());
  }
  return kExitOk;
}

}  // namespace

int cmd_data(const Argv& argv) {
  const char kTop[] = "usage: mofa data <stats|split> ...  (mofa data stats --help)\n";
  if (argv.empty()) return usage_error(kTop, "missing subcommand");
  if (argv[0] == "--help" || argv[0] == "-h") return std::printf("%s%s", kTop, kUsage), kExitOk;
  if (argv[0] == "stats") return stats(Argv(argv.begin() + 1, argv.end()));
  if (argv[0] == "split") return split(Argv(argv.begin() + 1, argv.end()));
  return usage_error(kTop, "unknown subcommand '" + argv[0] + "'");
}

}  // namespace mofa::cli

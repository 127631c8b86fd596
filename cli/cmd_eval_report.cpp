// mofa eval-report: several `mofa eval` results side by side in one
// Markdown table, CSV and plots (docs/results.md is built from these).
#include <cstdio>

#include "args.h"
#include "commands.h"
#include "eval/report.h"
#include "io/file_io.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa eval-report --out STEM [--name A,B,...] [--k K] RESULT.json...\n"
    "  Writes STEM.md, STEM.csv and STEM-<metric>.png; --name relabels the methods in order;\n"
    "  --k keeps only that keyframe count's rows.\n";

}  // namespace

int cmd_eval_report(const Argv& argv) {
  Args args(argv, {"out", "name", "k"}, {});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  if (!args.ok()) return usage_error(kUsage, args.error());
  if (!args.has("out") || args.positional().empty())
    return usage_error(kUsage, "give --out STEM and results");
  std::vector<std::string> names;
  if (args.has("name")) {
    std::string n = args.get("name"), item;
    for (char c : n + ",") {
      if (c == ',')
        names.push_back(item), item.clear();
      else
        item += c;
    }
    if (names.size() != args.positional().size())
      return usage_error(kUsage, "--name needs one name per result");
  }
  long only_k = 0;
  if (!args.get_int("k", 0, &only_k) || only_k < 0) return usage_error(kUsage, "--k takes a keyframe count");
  std::vector<EvalResult> results;
  std::string error;
  for (size_t i = 0; i < args.positional().size(); ++i) {
    EvalResult r;
    if (!read_eval_result(args.positional()[i], &r, &error)) return command_error("eval-report", error);
    if (!names.empty()) r.method = names[i];
    if (only_k > 0) {
      std::map<int, std::map<std::string, MetricStat>> kept;
      if (r.k.count(static_cast<int>(only_k))) kept[static_cast<int>(only_k)] = r.k[static_cast<int>(only_k)];
      r.k = std::move(kept);
    }
    results.push_back(std::move(r));
  }
  const std::string stem = args.get("out");
  const std::string md = eval_markdown(results);
  if (!write_file_atomic(stem + ".md", md, &error) ||
      !write_file_atomic(stem + ".csv", eval_csv(results), &error) ||
      !write_eval_plots(results, stem, &error))
    return command_error("eval-report", error);
  std::printf("%s", md.c_str());
  return kExitOk;
}

}  // namespace mofa::cli

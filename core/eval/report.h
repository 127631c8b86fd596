// Tables and plots of evaluation results, one or several methods side by
// side: what `mofa eval` writes next to its JSON and `mofa eval-report`
// builds for docs/results.md. No LibTorch.
#pragma once

#include <string>
#include <vector>

#include "eval/evaluate.h"

namespace mofa {

// One row per method and K: method,k,<metric>_mean,<metric>_std,...
std::string eval_csv(const std::vector<EvalResult>& results);
// A Markdown table like the paper's Table 3: "mean ± std" per metric, a
// dash for metrics a protocol does not report.
std::string eval_markdown(const std::vector<EvalResult>& results);
// stem-<metric>.png for each metric: mean against K, one line per method.
bool write_eval_plots(const std::vector<EvalResult>& results, const std::string& stem, std::string* error);

// Reads what eval_result_json wrote. False with *error naming the file.
bool read_eval_result(const std::string& path, EvalResult* out, std::string* error);

}  // namespace mofa

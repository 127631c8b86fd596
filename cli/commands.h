// The `mofa` command table. Each command group lives in its own cmd_*.cpp and
// receives the arguments after its own name ("mofa bvh check F" -> {"check","F"}).
#pragma once

#include <string>
#include <vector>

namespace mofa::cli {

using Argv = std::vector<std::string>;

int cmd_bvh(const Argv& args);            // cmd_bvh.cpp
int cmd_data(const Argv& args);           // cmd_data.cpp
int cmd_bench(const Argv& args);          // cmd_bench.cpp
int cmd_train(const Argv& args);          // cmd_train.cpp
int cmd_sample(const Argv& args);         // cmd_sample.cpp
int cmd_export(const Argv& args);         // cmd_export.cpp
int cmd_retarget(const Argv& args);       // cmd_retarget.cpp
int cmd_eval(const Argv& args);           // cmd_eval.cpp
int cmd_eval_report(const Argv& args);    // cmd_eval_report.cpp
int cmd_eval_drawn(const Argv& args);     // cmd_eval_drawn.cpp
int cmd_train_encoder(const Argv& args);  // cmd_train_encoder.cpp

}  // namespace mofa::cli

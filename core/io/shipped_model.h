// Where the model that ships with MoFA Studio lives, for every tool that
// loads "the" model when none is named (`mofa sample`, `mofa bench sample`,
// the editor). No LibTorch here.
#pragma once

#include <string>

namespace mofa {

// <source dir>/assets/models/mofa-cpu.mofa. The file may not exist yet (no
// model has been trained and committed); callers say so and suggest
// `mofa train` or an explicit model path.
std::string shipped_model_path();

}  // namespace mofa

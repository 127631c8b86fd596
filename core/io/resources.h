// Where the files that ship with MoFA Studio live (assets/, shaders/), for
// every tool that loads them: `mofa sample`, `mofa bench sample`, the
// editor. No LibTorch here.
#pragma once

#include <string>

namespace mofa {

// $MOFA_RESOURCE_DIR/relative when that variable is set (an installed copy
// elsewhere), else <source dir>/relative.
std::string resource_path(const std::string& relative);

// resource_path("assets/models/mofa-cpu.mofa"). The file may be missing
// (none trained and committed); callers say so and suggest `mofa train` or
// an explicit model path.
std::string shipped_model_path();
// resource_path("assets/models/mofa-live.mofa"): the smaller model of the
// live setting (model/live.h), the editor's preview while a drag goes on.
std::string live_model_path();
// The default model of a command: the live one for the live setting
// (`--live`), else the shipped one.
std::string default_model_path(bool live);
// The frozen FID motion encoder (`mofa train-encoder`).
std::string shipped_encoder_path();

}  // namespace mofa

// Between a ModelFile and a torch::nn::Module: the module's parameters and
// buffers, by their dotted names from named_parameters() / named_buffers(),
// are the file's tensors. Loading is strict like load_state_dict(strict):
// every module tensor must be in the file with the same shape and the file
// may hold no others, so a model/file mismatch is one clear error instead of
// a half-initialised network.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "io/model_file.h"

namespace mofa {

// Parameters then buffers, each as f32 on the CPU (integer buffers too:
// exact up to 2^24). Replaces *out.
void tensors_from_module(const torch::nn::Module& module, std::vector<NamedTensor>* out);

// Copies the tensors into the module's parameters and buffers in place
// (keeping their dtype and device), without recording gradients. False with
// *error listing every missing, unexpected or mis-shaped tensor; the module
// is then untouched.
bool load_module_tensors(const std::vector<NamedTensor>& tensors, torch::nn::Module& module,
                         std::string* error);

// write_model_file / read_model_file plus the two above. load_module fills
// *meta (config and normalisation; its tensors are left empty) when given.
bool save_module(const std::string& path, const torch::nn::Module& module, const nlohmann::json& config,
                 const std::vector<float>& norm_mean, const std::vector<float>& norm_std, bool fp16,
                 std::string* error);
bool load_module(const std::string& path, torch::nn::Module& module, ModelFile* meta, std::string* error);

}  // namespace mofa

#include "io/model_file_torch.h"

#include <unordered_map>

namespace mofa {
namespace {

// Parameters first, then buffers; names are unique across both in LibTorch.
std::vector<std::pair<std::string, torch::Tensor>> module_tensors(const torch::nn::Module& module) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : module.named_parameters(/*recurse=*/true)) out.emplace_back(p.key(), p.value());
  for (const auto& b : module.named_buffers(/*recurse=*/true)) out.emplace_back(b.key(), b.value());
  return out;
}

std::string shape_string(torch::IntArrayRef shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

}  // namespace

void tensors_from_module(const torch::nn::Module& module, std::vector<NamedTensor>* out) {
  out->clear();
  for (const auto& [name, tensor] : module_tensors(module)) {
    NamedTensor t;
    t.name = name;
    t.shape = tensor.sizes().vec();
    const torch::Tensor flat =
        tensor.detach().to(torch::kCPU, torch::kFloat32).contiguous().view({-1});  // (N)
    t.data.assign(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
    out->push_back(std::move(t));
  }
}

bool load_module_tensors(const std::vector<NamedTensor>& tensors, torch::nn::Module& module,
                         std::string* error) {
  std::unordered_map<std::string, const NamedTensor*> by_name;
  for (const NamedTensor& t : tensors) by_name.emplace(t.name, &t);
  const auto targets = module_tensors(module);

  // Check everything before touching the module.
  std::string problems;
  int count = 0;
  auto problem = [&](const std::string& p) {
    if (count++ < 10) problems += (problems.empty() ? "" : "; ") + p;
  };
  for (const auto& [name, tensor] : targets) {
    const auto it = by_name.find(name);
    if (it == by_name.end()) {
      problem("missing tensor '" + name + "' " + shape_string(tensor.sizes()));
      continue;
    }
    if (!torch::IntArrayRef(it->second->shape).equals(tensor.sizes())) {
      problem("tensor '" + name + "' is " + shape_string(it->second->shape) +
              " in the file, the model expects " + shape_string(tensor.sizes()));
    }
    by_name.erase(it);
  }
  for (const NamedTensor& t : tensors) {
    if (by_name.count(t.name)) problem("unexpected tensor '" + t.name + "' " + shape_string(t.shape));
  }
  if (count > 0) {
    *error = problems + (count > 10 ? " (and " + std::to_string(count - 10) + " more)" : "");
    return false;
  }

  torch::NoGradGuard no_grad;
  std::unordered_map<std::string, const NamedTensor*> lookup;
  for (const NamedTensor& t : tensors) lookup.emplace(t.name, &t);
  for (const auto& [name, tensor] : targets) {
    const NamedTensor& t = *lookup.at(name);
    // from_blob borrows t.data for the copy only; copy_ casts dtype/device.
    const torch::Tensor src = torch::from_blob(const_cast<float*>(t.data.data()), t.shape,
                                               torch::TensorOptions().dtype(torch::kFloat32));
    torch::Tensor dst = tensor;
    dst.copy_(src);
  }
  return true;
}

bool save_module(const std::string& path, const torch::nn::Module& module, const nlohmann::json& config,
                 const std::vector<float>& norm_mean, const std::vector<float>& norm_std, bool fp16,
                 std::string* error) {
  ModelFile file;
  file.config = config;
  file.norm_mean = norm_mean;
  file.norm_std = norm_std;
  tensors_from_module(module, &file.tensors);
  return write_model_file(path, file, fp16, error);
}

bool load_module(const std::string& path, torch::nn::Module& module, ModelFile* meta, std::string* error) {
  ModelFile file;
  if (!read_model_file(path, &file, error)) return false;
  std::string why;
  if (!load_module_tensors(file.tensors, module, &why)) {
    *error = path + ": does not match the model: " + why;
    return false;
  }
  if (meta) {
    file.tensors.clear();
    *meta = std::move(file);
  }
  return true;
}

}  // namespace mofa

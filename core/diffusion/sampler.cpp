#include "diffusion/sampler.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cassert>

#include "diffusion/sampler_common.h"

namespace mofa {
namespace sampler_detail {

at::Generator make_generator(uint64_t seed) { return at::detail::createCPUGenerator(seed); }

torch::Tensor randn(torch::IntArrayRef shape, at::Generator& gen) {
  return torch::randn(shape, gen, torch::TensorOptions().dtype(torch::kFloat32));  // (B,T,C)
}

Keyframes::Keyframes(const SampleOptions& options, torch::IntArrayRef shape) {
  assert((options.known == nullptr) == (options.known_mask == nullptr));
  if (!options.known || !options.known_mask) return;
  known_ = options.known->to(torch::kFloat32).expand(shape).contiguous();  // (B,T,C)
  mask_ = options.known_mask->ne(0).expand(shape).contiguous();            // (B,T,C) bool
}

torch::Tensor Keyframes::apply(const torch::Tensor& x) const {
  if (!active()) return x;
  return torch::where(mask_, known_, x);  // (B,T,C)
}

torch::Tensor predict_x0(const Denoiser& denoiser, const torch::Tensor& x, int t, const Keyframes& keys) {
  const torch::Tensor tt = torch::full({x.size(0)}, static_cast<int64_t>(t), torch::kInt64);  // (B)
  torch::Tensor x0 = denoiser(x, tt);                                                         // (B,T,C)
  assert(x0.sizes() == x.sizes());
  return keys.apply(x0.to(torch::kFloat32));  // (B,T,C)
}

bool keep_going(const SampleOptions& options, int step, int steps) {
  return !options.on_step || options.on_step(step, steps);
}

}  // namespace sampler_detail

std::unique_ptr<Sampler> make_sampler(const std::string& name, const Schedule& schedule) {
  if (name == "ddpm") return make_ddpm_sampler(schedule);
  if (name == "ddim") return make_ddim_sampler(schedule);
  if (name == "dpmpp") return make_dpmpp_2m_sampler(schedule);
  return nullptr;
}

}  // namespace mofa

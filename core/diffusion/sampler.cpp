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

namespace {

// The known values and mask expanded to the sample's shape once.
class Keyframes {
 public:
  Keyframes(const SampleOptions& options, torch::IntArrayRef shape) {
    assert((options.known == nullptr) == (options.known_mask == nullptr));
    if (!options.known || !options.known_mask) return;
    known_ = options.known->to(torch::kFloat32).expand(shape).contiguous();  // (B,T,C)
    mask_ = options.known_mask->ne(0).expand(shape).contiguous();            // (B,T,C) bool
  }
  // x (B,T,C) -> (B,T,C), equal to known wherever the mask is set (a select,
  // not a blend, so the known bits come through unchanged).
  torch::Tensor apply(const torch::Tensor& x) const { return mask_.defined() ? torch::where(mask_, known_, x) : x; }

 private:
  torch::Tensor known_;  // (B,T,C) float32
  torch::Tensor mask_;   // (B,T,C) bool
};

}  // namespace

torch::Tensor run_chain(const Denoiser& denoiser, torch::IntArrayRef shape, const SampleOptions& options,
                        const std::vector<int>& timesteps, const Step& step) {
  torch::NoGradGuard no_grad;
  at::Generator gen = make_generator(options.seed);
  const Keyframes keys(options, shape);
  const int n = static_cast<int>(timesteps.size());
  torch::Tensor x = randn(shape, gen);  // (B,T,C) x_{T-1}
  for (int i = 0; i < n; ++i) {
    const int t = timesteps[i];
    const torch::Tensor tt = torch::full({x.size(0)}, static_cast<int64_t>(t), torch::kInt64);  // (B)
    const torch::Tensor out = denoiser(x, tt);                                                  // (B,T,C)
    assert(out.sizes() == x.sizes());
    const torch::Tensor x0 = keys.apply(out.to(torch::kFloat32));  // (B,T,C)
    x = i + 1 == n ? x0 : step(t, timesteps[i + 1], x, x0, gen);
    if (options.on_step && !options.on_step(i + 1, n)) return {};
  }
  return keys.apply(x);  // (B,T,C)
}

}  // namespace sampler_detail

std::unique_ptr<Sampler> make_sampler(const std::string& name, const Schedule& schedule) {
  if (name == "ddpm") return make_ddpm_sampler(schedule);
  if (name == "ddim") return make_ddim_sampler(schedule);
  if (name == "dpmpp") return make_dpmpp_2m_sampler(schedule);
  return nullptr;
}

}  // namespace mofa

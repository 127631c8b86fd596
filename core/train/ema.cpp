#include "train/ema.h"

#include <algorithm>
#include <cassert>

namespace mofa {

double ema_decay_at(double decay, bool warmup, int64_t n) {
  if (!warmup) return decay;
  return std::min(decay, (1.0 + static_cast<double>(n)) / (10.0 + static_cast<double>(n)));
}

void ema_update(torch::nn::Module& ema, const torch::nn::Module& model, double decay) {
  torch::NoGradGuard no_grad;
  auto e = ema.parameters(/*recurse=*/true);
  const auto m = model.parameters(/*recurse=*/true);
  assert(e.size() == m.size());
  // In parameters() order, which is registration order for both instances.
  for (size_t i = 0; i < e.size(); ++i)
    e[i].mul_(decay).add_(m[i].detach(), 1.0 - decay);  // ema = d ema + (1-d) p
  auto eb = ema.buffers(/*recurse=*/true);
  const auto mb = model.buffers(/*recurse=*/true);
  assert(eb.size() == mb.size());
  for (size_t i = 0; i < eb.size(); ++i) eb[i].copy_(mb[i]);
}

void copy_weights(torch::nn::Module& to, const torch::nn::Module& from) {
  torch::NoGradGuard no_grad;
  auto t = to.parameters(/*recurse=*/true);
  const auto f = from.parameters(/*recurse=*/true);
  assert(t.size() == f.size());
  for (size_t i = 0; i < t.size(); ++i) t[i].copy_(f[i]);
  auto tb = to.buffers(/*recurse=*/true);
  const auto fb = from.buffers(/*recurse=*/true);
  assert(tb.size() == fb.size());
  for (size_t i = 0; i < tb.size(); ++i) tb[i].copy_(fb[i]);
}

}  // namespace mofa

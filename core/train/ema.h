// Exponential moving average of a model's weights (paper A.3), used for
// validation and for the exported model. ema = d * ema + (1 - d) * param
// for every parameter; buffers are copied (they are not trained).
#pragma once

#include <torch/torch.h>

#include <cstdint>

namespace mofa {

// The decay for the n-th update (0-based): `decay`, or with warm-up
// min(decay, (1 + n) / (10 + n)), so a short run's EMA is not stuck near
// the initial weights (0.999 needs ~1000 updates to forget them).
double ema_decay_at(double decay, bool warmup, int64_t n);

// Updates `ema` in place from `model`, which must have the same parameter
// and buffer names and shapes (two instances of one architecture). No graph.
void ema_update(torch::nn::Module& ema, const torch::nn::Module& model, double decay);

// Copies every parameter and buffer of `from` into `to` (same architecture).
void copy_weights(torch::nn::Module& to, const torch::nn::Module& from);

}  // namespace mofa

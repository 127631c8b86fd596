// The live setting: what the editor generates while a path point, a ring or
// a key is being dragged (its preview), and what `mofa sample --live`,
// `mofa eval --live` and `mofa eval-drawn --live` measure. Few DPM-Solver++
// steps: on this CPU a 120-frame clip costs about a tenth of the full 35
// steps (docs/results.md, "Live").
#pragma once

#include "model/generate_request.h"

namespace mofa {

constexpr int kLiveSteps = 4;
constexpr const char* kLiveSampler = "dpmpp";

inline void make_live(GenerateRequest* r) {
  r->steps = kLiveSteps;
  r->sampler = kLiveSampler;
  r->candidates = 1;
}

}  // namespace mofa

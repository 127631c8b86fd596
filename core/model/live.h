// The live setting: what the editor generates while a path point, a ring or
// a key is being dragged (its preview), and what `mofa sample --live`,
// `mofa eval --live` and `mofa eval-drawn --live` measure. Few DPM-Solver++
// steps: on this CPU a 120-frame clip costs about a tenth of the full 35
// steps (docs/results.md, "Live").
#pragma once

#include "model/generate_request.h"

namespace mofa {

constexpr int kLiveSteps = 4;
// A preview redoes at most this many frames of a longer edit, the middle of
// the frames it changed (a moved path point reshapes its spline two
// segments either side: 321 frames of long_path.json's); the release pass
// redoes all of them. 40 and Regenerate range's 40 frames of context each
// side make one model window, so a drag in a long clip costs what one in a
// 120-frame clip does (update p95 57-72 ms against 81-84 at 80 frames on
// long_path.json, docs/results.md L).
constexpr int kLiveRangeFrames = 40;
inline void clamp_live_range(int* first, int* last) {
  if (*last - *first + 1 <= kLiveRangeFrames) return;
  *first = (*first + *last + 1 - kLiveRangeFrames) / 2;
  *last = *first + kLiveRangeFrames - 1;
}
constexpr const char* kLiveSampler = "dpmpp";

inline void make_live(GenerateRequest* r) {
  r->steps = kLiveSteps;
  r->sampler = kLiveSampler;
  r->candidates = 1;
}

}  // namespace mofa

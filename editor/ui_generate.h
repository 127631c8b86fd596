// The generation job's state (ui_generate.cpp): the worker, the candidates
// of the last run and the frames Regenerate range redoes.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "clip/clip.h"
#include "generation.h"

namespace mofa {

struct GenerationJob {
  std::unique_ptr<Generation> generation;
  std::vector<std::shared_ptr<const Clip>> candidates;  // of the last run; the chosen one is `generated`
  std::vector<std::vector<float>> candidate_contacts;   // their contacts (DocumentData::generated_contacts)
  int range_first = -1, range_last = -1;  // the frames Regenerate range redoes (shift+drag on the ruler); -1: none
  bool range_set = false;  // the user set the range (drag or fields): only then is its band drawn
  std::shared_ptr<const Clip> range_base;  // while a range job runs: the clip its results are spliced into
  std::vector<float> range_contacts;       // and that clip's contact probabilities
  int first = 0, last = 0, offset = 0;     // the running range job's frames; its request starts at offset
  double pressed_at = 0.0;
  uint64_t changes = 0;       // the document's change count when the running job started
  bool warned_stale = false;  // an edit since then has been pointed out
  float longest_frame_ms = 0.0f;
};

}  // namespace mofa

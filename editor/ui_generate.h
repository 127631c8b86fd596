// The generation job's state (ui_generate.cpp): the worker, the candidates
// of the last run and the frames Regenerate range redoes.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "clip/clip.h"
#include "document/document_data.h"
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
  bool orphaned = false;  // dropped while running (App::drop_job): its result goes unseen

  // Live mode (docs/editor.md "Live"): an edit regenerates in the background,
  // with the live setting (model/live.h) while a drag is under way and the
  // full one once it ends; a newer edit cancels older work (latest wins).
  bool live = true;
  enum class Kind { kGenerate, kLive, kRelease } kind = Kind::kGenerate;  // the job running or last run
  DocumentData asked;          // the inputs (document_request.h same_inputs) of the newest job started
  DocumentData shown;          // the inputs the shown generated clip was made from
  uint64_t shown_changes = 0;  // the document's change count when that clip's job started
  bool release_pending = false;  // a live preview is shown: the full setting runs when the drag ends
};

}  // namespace mofa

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

// What a job was asked, kept with it until its result is taken (a live
// job may wait behind another: generation.h submit).
struct JobInputs {
  enum class Kind { kGenerate, kLive, kRelease } kind = Kind::kGenerate;
  uint64_t id = 0;             // GenerationJob::submitted when it was submitted
  DocumentData asked;          // the document's inputs (document_request.h same_inputs)
  uint64_t changes = 0;        // the document's change count then
  double pressed_at = 0.0;
  std::shared_ptr<const Clip> range_base;  // a range job: the clip its result is spliced into
  std::vector<float> range_contacts;       // and that clip's contact probabilities
  int first = 0, last = 0, offset = 0;     // its frames; its request starts at offset
};

struct GenerationJob {
  using Kind = JobInputs::Kind;
  std::unique_ptr<Generation> generation;
  std::vector<std::shared_ptr<const Clip>> candidates;  // of the last run; the chosen one is `generated`
  std::vector<std::vector<float>> candidate_contacts;   // their contacts (DocumentData::generated_contacts)
  int range_first = -1, range_last = -1;  // the frames Regenerate range redoes (shift+drag on the ruler); -1: none
  bool range_set = false;  // the user set the range (drag or fields): only then is its band drawn
  bool warned_stale = false;  // an edit since the running Generate started has been pointed out
  float longest_frame_ms = 0.0f;
  uint64_t submitted = 0;       // jobs submitted so far
  uint64_t dropped_through = 0;  // results of jobs up to this id go unseen (App::drop_job)

  // Live mode (docs/editor.md "Live"): an edit regenerates in the background,
  // with the live setting (model/live.h) while a drag is under way and the
  // full one once it ends; newer input supersedes older work (latest wins).
  bool live = true;
  Kind kind = Kind::kGenerate;  // of the newest job submitted
  DocumentData asked;           // its inputs (document_request.h same_inputs)
  uint64_t changes = 0;         // the document's change count when it was submitted
  DocumentData shown;          // the inputs the shown generated clip was made from
  uint64_t shown_changes = 0;  // the document's change count when that clip's job started
  bool release_pending = false;  // a live preview is shown: the full setting runs when the drag ends
};

}  // namespace mofa

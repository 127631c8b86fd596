#include "document/document_request.h"

#include "document/edits.h"

namespace mofa {

GenerateRequest request_from_document(const DocumentData& d) {
  GenerateRequest r;
  r.frames = d.settings.frames;
  r.keyframes = d.keys;
  r.path = model_path(d);  // what the viewport draws
  r.exact_keyframes = d.settings.exact_keyframes;
  r.exact_path = d.settings.exact_path;
  r.sampler = d.settings.sampler;
  r.steps = d.settings.steps;
  r.seed = d.settings.seed;
  r.candidates = d.settings.candidates;
  return r;
}

}  // namespace mofa

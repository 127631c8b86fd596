// The immutable request a Generate press sends to the model, built from the
// document: its path (edits.h model_path), keyframes and settings, as they
// are now; and the request that regenerates only a range of the clip.
#pragma once

#include <string>

#include "document/document_data.h"
#include "model/generate_request.h"

namespace mofa {

GenerateRequest request_from_document(const DocumentData& data);

// Regenerate frames [first, last] of the generated clip and keep the rest.
// The request covers only the range and kRangeContext frames on each side
// (so its cost is the range's, not the clip's): its frame 0 is the clip's
// frame *offset. Every covered frame outside the range becomes a keyframe
// with its root (imputed exactly, so the model fills the range against the
// clip on both sides), plus the document's keys and path inside the range.
// False with *error when there is no generated clip of the document's
// length, rate and rig, or the range is not inside it.
constexpr int kRangeContext = 40;

// What a generation depends on: the path, the keys and the settings that
// reach the request (Lock feet does not).
bool same_inputs(const DocumentData& a, const DocumentData& b);
// The frames [*first, *last] whose request differs between `before` and
// `after` (the dense path the model is sent, the keys): false when none do.
// Settings that differ make it the whole clip.
bool changed_frames(const DocumentData& before, const DocumentData& after, int* first, int* last);
  // 2 s: the blend's reach (GenerateRequest::blend_seconds)
bool range_request(const DocumentData& data, int first, int last, GenerateRequest* out, int* offset,
                   std::string* error);

// `fresh` inside [first, last] and `old` outside it, frame for frame, where
// fresh's frame 0 is old's frame `offset` (the model's frames outside the
// range equal old's to float rounding; this makes them bitwise). Same skeleton.
Clip splice_range(const Clip& old, const Clip& fresh, int first, int last, int offset);
// The same for contact probabilities (rows of frames x F, as generate()
// gives them; `frames` is old's): empty unless both have rows of one width.
std::vector<float> splice_range(const std::vector<float>& old, const std::vector<float>& fresh, int frames,
                                int first, int last, int offset);

}  // namespace mofa

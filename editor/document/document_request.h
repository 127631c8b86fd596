// The immutable request a Generate press sends to the model, built from the
// document: its path (edits.h model_path), keyframes and
// settings, as they are now.
#pragma once

#include "document/document_data.h"
#include "model/generate_request.h"

namespace mofa {

GenerateRequest request_from_document(const DocumentData& data);

}  // namespace mofa

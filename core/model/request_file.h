// The keyframe request file (.json) `mofa sample --keys` reads: a
// GenerateRequest as JSON, with keyframe poses inline or taken from BVH
// files. Format: docs/file-formats.md, "Keyframe request (.json)". No
// LibTorch here.
#pragma once

#include <string>

#include "model/generate_request.h"

namespace mofa {

// Parses `path` into *out (starting from GenerateRequest's defaults).
// `skeleton` is the model's: inline poses must have one rotation per joint,
// BVH poses its joints by name and order. Checks types and structure;
// frame ranges are validate_generate_request's (the caller may still
// change frames). False with *error starting "PATH: " and naming the field
// (or the JSON parser's line and column); *out is then untouched.
bool read_request_file(const std::string& path, const Skeleton& skeleton, GenerateRequest* out,
                       std::string* error);

}  // namespace mofa

// The project file: the document as JSON with a schema version.
//
//   {"mofa_project": 2, "settings": {...}, "rig": <skeleton JSON>,
//    "path": [{"frame": 0, "x": 0, "z": 0, "heading": 0.3?}, ...],
//    "keys": [{"frame": 0, "root": [x,y,z], "rotations": [[w,x,y,z], ...]}, ...],
//    "reference": "walk.bvh"?, "generated": <clip>?}
//
// <clip> = {"fps": 20, "skeleton": <skeleton JSON>, "root": [[x,y,z], ...],
// "rotations": [[w,x,y,z], ...] (frame-major)}. docs/file-formats.md has
// the fields. Version 1 (the first drafts) kept the settings' fields at the
// top level; it still loads.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "document/document_data.h"

namespace mofa {

constexpr int kProjectVersion = 2;

// <clip> alone (the recovery file keeps the candidates so). False with
// *error naming `field` ("candidates[1].rotations: ...").
nlohmann::json clip_to_json(const Clip& clip);
bool clip_from_json(const nlohmann::json& j, const std::string& field, std::shared_ptr<const Clip>* out,
                    std::string* error);

// `project_dir` makes the reference path relative when it lies below it.
nlohmann::json project_to_json(const DocumentData& data, const std::string& project_dir);

// Reads and validates; *error names the file and the field
// ("shot.json: keys[1].rotations[4]: expected [w, x, y, z]"). A reference
// BVH that cannot be read is not an error: the project loads without it and
// *warnings says why. *out is untouched on failure.
bool project_from_json(const nlohmann::json& j, const std::string& file, DocumentData* out, std::string* error,
                       std::vector<std::string>* warnings);

// Writes a temporary file beside `path`, flushes it to disk and renames it
// over `path`: a full disk or a read-only folder leaves the old file as it
// was. False with *error naming the file.
bool save_project(const std::string& path, const DocumentData& data, std::string* error);
bool load_project(const std::string& path, DocumentData* out, std::string* error,
                  std::vector<std::string>* warnings);

}  // namespace mofa

// Per-clip quality marks for QADT. A manifest is JSON:
//   {"version": 1, "default": "high",
//    "rules": [{"match": "Bandai-Namco-Research-Motiondataset-1/*", "quality": "low"}]}
// `match` is a shell glob (fnmatch, '*' crosses '/') on the clip's path
// relative to the corpus root; the last matching rule wins.
#pragma once

#include <string>
#include <vector>

#include "data/corpus.h"

namespace mofa {

struct QualityRule {
  std::string match;
  Quality quality = Quality::kHigh;
};

struct QualityManifest {
  Quality default_quality = Quality::kHigh;
  std::vector<QualityRule> rules;

  Quality quality_of(const std::string& rel_path) const;
};

bool parse_quality_manifest(const std::string& text, const std::string& filename, QualityManifest* out,
                            std::string* error);
bool load_quality_manifest(const std::string& path, QualityManifest* out, std::string* error);
void apply_quality(const QualityManifest& manifest, Corpus* corpus);
const char* quality_name(Quality q);

}  // namespace mofa

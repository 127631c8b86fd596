#include "data/quality.h"

#include <fnmatch.h>

#include <nlohmann/json.hpp>

#include "data/corpus_scan.h"

namespace mofa {
namespace {

bool parse_quality(const nlohmann::json& v, Quality* q) {
  if (!v.is_string()) return false;
  const std::string s = v.get<std::string>();
  if (s == "high") *q = Quality::kHigh;
  else if (s == "low") *q = Quality::kLow;
  else return false;
  return true;
}

}  // namespace

Quality QualityManifest::quality_of(const std::string& rel_path) const {
  Quality q = default_quality;
  for (const QualityRule& r : rules)
    if (fnmatch(r.match.c_str(), rel_path.c_str(), 0) == 0) q = r.quality;
  return q;
}

bool parse_quality_manifest(const std::string& text, const std::string& filename, QualityManifest* out,
                            std::string* error) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse errors and number overflow (1e400)
    *error = filename + ":0: not valid JSON: " + e.what();
    return false;
  }
  QualityManifest m;
  if (!j.is_object() || !j.contains("version") || j["version"] != 1) {
    *error = filename + ":0: expected an object with \"version\": 1";
    return false;
  }
  if (j.contains("default") && !parse_quality(j["default"], &m.default_quality)) {
    *error = filename + ":0: \"default\" must be \"high\" or \"low\"";
    return false;
  }
  if (j.contains("rules")) {
    if (!j["rules"].is_array()) {
      *error = filename + ":0: \"rules\" must be an array";
      return false;
    }
    for (size_t i = 0; i < j["rules"].size(); ++i) {
      const auto& r = j["rules"][i];
      QualityRule rule;
      if (!r.is_object() || !r.contains("match") || !r["match"].is_string() || !r.contains("quality") ||
          !parse_quality(r["quality"], &rule.quality)) {
        *error = filename + ":0: rules[" + std::to_string(i) +
                 "] needs \"match\" (a glob) and \"quality\" (\"high\" or \"low\")";
        return false;
      }
      rule.match = r["match"].get<std::string>();
      m.rules.push_back(rule);
    }
  }
  *out = std::move(m);
  return true;
}

bool load_quality_manifest(const std::string& path, QualityManifest* out, std::string* error) {
  std::string text;
  return read_whole_file(path, &text, error) && parse_quality_manifest(text, path, out, error);
}

void apply_quality(const QualityManifest& manifest, Corpus* corpus) {
  for (ClipInfo& info : corpus->infos) info.quality = manifest.quality_of(info.path);
}

const char* quality_name(Quality q) { return q == Quality::kLow ? "low" : "high"; }

}  // namespace mofa

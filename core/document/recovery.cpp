#include "document/recovery.h"

#include <ctime>
#include <cstdlib>
#include <filesystem>

#include "document/project_file.h"
#include "io/file_io.h"

namespace mofa {

std::string state_dir() {
  if (const char* d = std::getenv("MOFA_STATE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_STATE_HOME"); d && *d) return std::string(d) + "/mofa-studio";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : "/tmp") + "/.local/state/mofa-studio";
}

std::string recovery_path() { return state_dir() + "/recovery.json"; }

bool write_recovery(const DocumentData& data, const Candidates& candidates, const std::string& original_path,
                    std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(state_dir(), ec);
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  // Absolute: the next session may start in another folder.
  const std::string original =
      original_path.empty() ? "" : std::filesystem::absolute(original_path, ec).lexically_normal().string();
  const std::string dir = original.empty() ? "" : std::filesystem::path(original).parent_path().string();
  nlohmann::json j = {{"original", original}, {"written_at", when}, {"project", project_to_json(data, dir)}};
  // The chosen candidate is the project's "generated": written once, its place kept as "chosen".
  nlohmann::json others = nlohmann::json::array();
  for (size_t i = 0; i < candidates.clips.size(); ++i) {
    if (candidates.clips[i] == data.generated) {
      j["chosen"] = i;
      continue;
    }
    others.push_back({{"clip", clip_to_json(*candidates.clips[i])}, {"contacts", candidates.contacts[i]}});
  }
  if (!candidates.clips.empty()) j["candidates"] = others;
  return write_file_atomic(recovery_path(), j.dump() + "\n", error);
}

bool read_recovery(Recovery* out, std::string* error) {
  const std::string path = recovery_path();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  std::string text;
  if (!read_file(path, &text, error)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    Recovery r;
    r.original_path = j.at("original").get<std::string>();
    r.written_at = j.at("written_at").get<std::string>();
    // Relative references were written relative to the original's folder.
    const std::string as_file = r.original_path.empty() ? path : r.original_path;
    if (!project_from_json(j.at("project"), as_file, &r.data, error, nullptr)) return false;
    if (j.contains("candidates")) {
      const nlohmann::json& c = j["candidates"];
      for (size_t i = 0; i < c.size(); ++i) {
        const std::string field = "candidates[" + std::to_string(i) + "]";
        // A candidate is checked as the document's clip would be.
        DocumentData as_generated = r.data;
        if (!clip_from_json(c[i].at("clip"), field + ".clip", &as_generated.generated, error)) {
          *error = path + ": " + *error;
          return false;
        }
        as_generated.generated_contacts = c[i].at("contacts").get<std::vector<float>>();
        if (!validate_document(as_generated, error)) {
          *error = path + ": " + field + ": " + *error;
          return false;
        }
        r.candidates.clips.push_back(as_generated.generated);
        r.candidates.contacts.push_back(std::move(as_generated.generated_contacts));
      }
      if (j.contains("chosen")) {
        const size_t chosen = j["chosen"].get<size_t>();
        if (!r.data.generated || chosen > r.candidates.clips.size()) {
          *error = path + ": chosen: " + std::to_string(chosen) + " is not a candidate";
          return false;
        }
        r.candidates.clips.insert(r.candidates.clips.begin() + chosen, r.data.generated);
        r.candidates.contacts.insert(r.candidates.contacts.begin() + chosen, r.data.generated_contacts);
      }
    }
    *out = std::move(r);
    return true;
  } catch (const std::exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
}

void discard_recovery() {
  std::error_code ec;
  std::filesystem::remove(recovery_path(), ec);
}

}  // namespace mofa

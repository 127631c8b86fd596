#include "prefs.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "document/project_file.h"
#include "io/file_io.h"

namespace mofa {

std::string Prefs::new_document_path(const char* home) const {
  namespace fs = std::filesystem;
  fs::path folder = !recent.empty() ? fs::path(recent.front()).parent_path() : fs::path(home ? home : "");
  std::error_code ec;
  if (folder.empty() || !fs::is_directory(folder, ec)) folder = home && *home ? fs::path(home) : fs::current_path(ec);
  return (folder / "untitled.json").string();
}

void Prefs::add_recent(const std::string& path) {
  recent.erase(std::remove(recent.begin(), recent.end(), path), recent.end());
  recent.insert(recent.begin(), path);
  if (recent.size() > kMaxRecent) recent.resize(kMaxRecent);
}

std::string prefs_path() {
  if (const char* d = std::getenv("MOFA_STATE_DIR"); d && *d) return std::string(d) + "/prefs.json";
  if (const char* d = std::getenv("XDG_CONFIG_HOME"); d && *d)
    return std::string(d) + "/mofa-studio/prefs.json";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : "/tmp") + "/.config/mofa-studio/prefs.json";
}

Prefs load_prefs(std::string* warning) {
  Prefs p;
  std::error_code ec;
  std::string text;
  if (!std::filesystem::exists(prefs_path(), ec)) return p;
  if (!read_file(prefs_path(), &text, warning)) return p;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    p.autosave_seconds = std::clamp(j.value("autosave_seconds", 30), 0, 3600);
    const int m = j.value("msaa_samples", -1);
    p.msaa_samples = m == 0 || m == 2 || m == 4 || m == 8 ? m : -1;
    p.play_after_generate = j.value("play_after_generate", false);
    p.pace_clicked_points = j.value("pace_clicked_points", true);
    p.orbit_degrees_per_pixel = std::clamp(j.value("orbit_degrees_per_pixel", 0.3f), 0.05f, 2.0f);
    p.native_file_dialogs = j.value("native_file_dialogs", true);
    for (const auto& r : j.value("recent", nlohmann::json::array())) {
      if (r.is_string() && p.recent.size() < Prefs::kMaxRecent) p.recent.push_back(r.get<std::string>());
    }
  } catch (const std::exception& e) {
    *warning = prefs_path() + ": ignored (" + e.what() + ")";
    return Prefs{};
  }
  return p;
}

bool save_prefs(const Prefs& p, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(prefs_path()).parent_path(), ec);
  const nlohmann::json j = {{"autosave_seconds", p.autosave_seconds},
                            {"msaa_samples", p.msaa_samples},
                            {"play_after_generate", p.play_after_generate},
                            {"pace_clicked_points", p.pace_clicked_points},
                            {"orbit_degrees_per_pixel", p.orbit_degrees_per_pixel},
                            {"native_file_dialogs", p.native_file_dialogs},
                            {"recent", p.recent}};
  return write_file_atomic(prefs_path(), j.dump(1) + "\n", error);
}

}  // namespace mofa

#include "data/corpus_scan.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include <sys/stat.h>

#include "io/file_io.h"

namespace fs = std::filesystem;

namespace mofa {
namespace {

bool has_bvh_extension(const fs::path& p) { return lower_extension(p.string()) == ".bvh"; }

// cfg/<kind>_label.txt of the nearest ancestor folder (below root) that has one.
std::string find_label_list(const fs::path& root, fs::path dir, const char* kind) {
  for (;;) {
    const fs::path candidate = dir / "cfg" / (std::string(kind) + "_label.txt");
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.lexically_relative(root).generic_string();
    if (dir == root || !dir.has_parent_path() || dir.parent_path() == dir) return "";
    dir = dir.parent_path();
  }
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

}  // namespace

bool read_whole_file(const std::string& path, std::string* out, std::string* error) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    *error = path + ":0: cannot open: " + std::strerror(errno);
    return false;
  }
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  if (size < 0) {
    std::fclose(f);
    *error = path + ":0: cannot read its size";
    return false;
  }
  out->resize(static_cast<size_t>(size));
  const size_t got = size ? std::fread(&(*out)[0], 1, out->size(), f) : 0;
  std::fclose(f);
  if (got != out->size()) {
    *error = path + ":0: short read";
    return false;
  }
  return true;
}

bool stat_file(const std::string& path, uint64_t* size, int64_t* mtime_ns) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return false;
  *size = static_cast<uint64_t>(st.st_size);
  *mtime_ns = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return true;
}

bool scan_corpus(const std::string& root_text, std::vector<CorpusFile>* files, std::string* error) {
  files->clear();
  std::error_code ec;
  const fs::path root = fs::absolute(root_text, ec);
  if (ec || !fs::is_directory(root, ec)) {
    *error = root_text + ":0: not a folder (the corpus root; unpack the data or pass --root)";
    return false;
  }
  std::map<std::string, std::string> label_lists;  // folder -> "content|style"
  for (fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec) || !has_bvh_extension(it->path())) continue;
    CorpusFile file;
    file.rel_path = it->path().lexically_relative(root).generic_string();
    if (!stat_file(it->path().string(), &file.size, &file.mtime_ns)) continue;  // vanished meanwhile
    fs::path json = it->path();
    json.replace_extension(".json");
    if (fs::is_regular_file(json, ec)) {
      file.label_files.push_back(json.lexically_relative(root).generic_string());
      const std::string dir = it->path().parent_path().string();
      auto found = label_lists.find(dir);
      if (found == label_lists.end()) {
        found = label_lists.emplace(dir, find_label_list(root, it->path().parent_path(), "content") + "|" +
                                             find_label_list(root, it->path().parent_path(), "style")).first;
      }
      const std::string& lists = found->second;
      const size_t bar = lists.find('|');
      file.label_files.push_back(lists.substr(0, bar));
      file.label_files.push_back(lists.substr(bar + 1));
    }
    files->push_back(std::move(file));
  }
  if (ec) {
    *error = root_text + ":0: cannot list: " + ec.message();
    return false;
  }
  std::sort(files->begin(), files->end(),
            [](const CorpusFile& a, const CorpusFile& b) { return a.rel_path < b.rel_path; });
  return true;
}

ClipInfo read_clip_info(const std::string& root, const CorpusFile& file, LabelLists* lists,
                        std::vector<std::string>* warnings) {
  ClipInfo info;
  info.path = file.rel_path;
  const size_t slash = file.rel_path.find('/');
  if (slash != std::string::npos) info.dataset = file.rel_path.substr(0, slash);
  if (file.label_files.empty()) return info;

  const std::string json_path = root + "/" + file.label_files[0];
  std::string text, error;
  if (!read_whole_file(json_path, &text, &error)) {
    warnings->push_back(error);
    return info;
  }
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  auto label = [&](const char* key, size_t list_index) -> std::string {
    if (!j.is_object() || !j.contains(key)) return "";
    const auto& v = j[key];
    if (!v.is_number_integer()) {
      warnings->push_back(json_path + ":1: \"" + key + "\" is not an integer");
      return "";
    }
    const long index = v.get<long>();
    if (file.label_files[list_index].empty()) return std::to_string(index);
    auto cached = lists->find(file.label_files[list_index]);
    if (cached == lists->end()) {
      cached = lists->emplace(file.label_files[list_index], read_lines(root + "/" + file.label_files[list_index])).first;
    }
    const std::vector<std::string>& names = cached->second;
    if (index < 0 || index >= static_cast<long>(names.size())) {
      warnings->push_back(json_path + ":1: \"" + key + "\" index " + std::to_string(index) + " is outside " +
                          file.label_files[list_index]);
      return std::to_string(index);
    }
    return names[static_cast<size_t>(index)];
  };
  if (j.is_discarded()) {
    warnings->push_back(json_path + ":1: not valid JSON");
    return info;
  }
  info.content = label("content", 1);
  info.style = label("style", 2);
  return info;
}

}  // namespace mofa

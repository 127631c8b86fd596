#include "data/corpus.h"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "bvh/bvh.h"
#include "data/content_hash.h"
#include "data/corpus_cache.h"
#include "data/corpus_scan.h"

namespace fs = std::filesystem;

namespace mofa {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool hash_file(const std::string& path, uint64_t* hash) {
  std::string bytes, error;
  if (!read_whole_file(path, &bytes, &error)) return false;
  *hash = content_hash(bytes.data(), bytes.size());
  return true;
}

// The inputs as they are on disk now, hashes not yet known: every BVH (size
// and mtime from the scan), then every label file once, sorted.
std::vector<CacheInput> current_inputs(const std::string& root, const std::vector<CorpusFile>& files) {
  std::vector<CacheInput> inputs;
  std::set<std::string> labels;
  for (const CorpusFile& f : files) {
    inputs.push_back({f.rel_path, f.size, f.mtime_ns, 0});
    for (const std::string& p : f.label_files)
      if (!p.empty()) labels.insert(p);
  }
  for (const std::string& p : labels) {
    CacheInput in{p, 0, 0, 0};
    if (stat_file(root + "/" + p, &in.size, &in.mtime_ns)) inputs.push_back(in);
  }
  return inputs;
}

// True when the cache's inputs are exactly the files now on disk with the same
// content. Same size and mtime is trusted; otherwise the content is hashed, so
// a touched but unchanged file does not force a rebuild.
bool cache_is_current(const std::string& root, const std::vector<CacheInput>& current,
                      const std::vector<CacheInput>& cached, std::string* why) {
  if (current.size() != cached.size()) {
    *why = "the set of files changed";
    return false;
  }
  std::map<std::string, const CacheInput*> by_path;
  for (const CacheInput& in : cached) by_path[in.rel_path] = &in;
  for (const CacheInput& now : current) {
    auto it = by_path.find(now.rel_path);
    if (it == by_path.end()) {
      *why = now.rel_path + " is new";
      return false;
    }
    const CacheInput& then = *it->second;
    if (now.size != then.size) {
      *why = now.rel_path + " changed";
      return false;
    }
    uint64_t hash = 0;
    if (now.mtime_ns != then.mtime_ns && (!hash_file(root + "/" + now.rel_path, &hash) || hash != then.hash)) {
      *why = now.rel_path + " changed";
      return false;
    }
  }
  return true;
}

struct Parsed {
  Clip clip;
  std::string error;
  uint64_t hash = 0;
  bool ok = false;
};

void parse_all(const std::string& root, const std::vector<CorpusFile>& files, int threads,
               std::vector<Parsed>* out) {
  out->assign(files.size(), Parsed{});
  std::atomic<size_t> next{0};
  auto work = [&]() {
    std::string text;
    for (size_t i; (i = next.fetch_add(1)) < files.size();) {
      Parsed& p = (*out)[i];
      const std::string path = root + "/" + files[i].rel_path;
      if (!read_whole_file(path, &text, &p.error)) continue;
      p.hash = content_hash(text.data(), text.size());
      BvhDocument doc;
      p.ok = parse_bvh(text, path, &doc, &p.error) && clip_from_bvh(doc, path, &p.clip, &p.error);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

}  // namespace

bool load_corpus(const CorpusOptions& options, Corpus* corpus, std::string* error, CorpusLoadReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  CorpusLoadReport local_report;
  CorpusLoadReport& rep = report ? *report : local_report;
  rep = CorpusLoadReport{};

  std::vector<CorpusFile> files;
  if (!scan_corpus(options.root, &files, error)) return false;
  const std::string root = fs::absolute(options.root).lexically_normal().string();
  *corpus = Corpus{};
  corpus->root = root;

  std::vector<CacheInput> inputs = current_inputs(root, files);
  if (!options.cache_path.empty()) {
    std::vector<CacheInput> cached;
    std::string why;
    if (!read_corpus_cache(options.cache_path, &cached, corpus, &why)) {
      rep.cache_status = "rebuilt: " + why;
    } else if (!cache_is_current(root, inputs, cached, &why)) {
      rep.cache_status = "rebuilt: " + why;
    } else {
      corpus->root = root;
      rep.from_cache = true;
      rep.cache_status = "current";
      rep.seconds = seconds_since(t0);
      return true;
    }
    *corpus = Corpus{};
    corpus->root = root;
  }

  const int threads = options.threads > 0 ? options.threads
                                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<Parsed> parsed;
  parse_all(root, files, threads, &parsed);

  LabelLists lists;
  for (size_t i = 0; i < files.size(); ++i) {
    inputs[i].hash = parsed[i].hash;
    if (!parsed[i].ok) {
      corpus->warnings.push_back(parsed[i].error);
      continue;
    }
    corpus->infos.push_back(read_clip_info(root, files[i], &lists, &corpus->warnings));
    corpus->clips.push_back(std::move(parsed[i].clip));
  }
  if (corpus->clips.empty()) {
    *error = options.root + ":0: no readable BVH file under this folder" +
             (corpus->warnings.empty() ? "" : " (first problem: " + corpus->warnings[0] + ")");
    return false;
  }

  if (!options.cache_path.empty()) {
    for (size_t i = files.size(); i < inputs.size(); ++i) hash_file(root + "/" + inputs[i].rel_path, &inputs[i].hash);
    std::string why;
    if (!write_corpus_cache(options.cache_path, inputs, *corpus, &why)) {
      // The corpus is loaded; only the next load will be slower.
      rep.cache_status += " (not saved: " + why + ")";
    }
  }
  rep.seconds = seconds_since(t0);
  return true;
}

std::string default_cache_path(const std::string& root) {
  std::string dir;
  if (const char* d = std::getenv("MOFA_CACHE_DIR"); d && *d) {
    dir = d;
  } else if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) {
    dir = std::string(x) + "/mofa";
  } else if (const char* h = std::getenv("HOME"); h && *h) {
    dir = std::string(h) + "/.cache/mofa";
  } else {
    dir = ".mofa-cache";
  }
  const std::string abs = fs::absolute(root).lexically_normal().string();
  char name[40];
  std::snprintf(name, sizeof name, "corpus-%016llx.bin",
                static_cast<unsigned long long>(content_hash(abs.data(), abs.size())));
  return dir + "/" + name;
}

std::string default_corpus_root() {
  if (const char* r = std::getenv("MOFA_DATA_ROOT"); r && *r) return r;
  return std::string(MOFA_SOURCE_DIR) + "/data/bandai-namco-motion";
}

}  // namespace mofa

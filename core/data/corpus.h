// The motion corpus: every BVH under a root folder, with labels, loaded in
// parallel and cached in one binary file keyed by the files' content.
#pragma once

#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa {

enum class Quality : unsigned char { kHigh = 0, kLow = 1 };

struct ClipInfo {
  std::string path;     // relative to the corpus root, '/' separated
  std::string dataset;  // first path component ("Bandai-...-2"), "" at the top
  std::string content;  // label from the clip's .json + cfg/content_label.txt; "" if none
  std::string style;    // same for style
  Quality quality = Quality::kHigh;
};

struct Corpus {
  std::string root;
  std::vector<ClipInfo> infos;  // sorted by path; infos[i] describes clips[i]
  std::vector<Clip> clips;      // at the files' own frame rate
  std::vector<std::string> warnings;  // files skipped, each "FILE:LINE: message"
};

struct CorpusOptions {
  std::string root;        // folder to scan recursively for *.bvh
  std::string cache_path;  // "" = no cache
  int threads = 0;         // 0 = hardware concurrency
};

struct CorpusLoadReport {
  bool from_cache = false;
  std::string cache_status;  // why the cache was used, rebuilt or not written
  double seconds = 0.0;
};

// Loads the corpus. Files that fail to parse are skipped and listed in
// corpus->warnings; false (with *error) only when the root cannot be read or
// holds no usable clip. A broken or stale cache is rebuilt, never trusted.
bool load_corpus(const CorpusOptions& options, Corpus* corpus, std::string* error,
                 CorpusLoadReport* report = nullptr);

// Where the CLI keeps the cache for `root`: $MOFA_CACHE_DIR, else
// $XDG_CACHE_HOME/mofa, else ~/.cache/mofa, one file per root.
std::string default_cache_path(const std::string& root);

// The corpus root used when none is given: $MOFA_DATA_ROOT, else
// <source dir>/data/bandai-namco-motion (what the set-up scripts unpack).
std::string default_corpus_root();

}  // namespace mofa

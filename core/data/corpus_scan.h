// Finding the corpus' files and their labels; no BVH parsing here.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "data/corpus.h"

namespace mofa {

struct CorpusFile {
  std::string rel_path;  // relative to the root, '/' separated
  uint64_t size = 0;
  int64_t mtime_ns = 0;
  // The .json label next to the BVH, and the cfg/*.txt it indexes, are part of
  // the cache key too: changing a label must rebuild.
  // Either empty or {json, content list, style list}; a list is "" when absent.
  std::vector<std::string> label_files;
};

// All *.bvh under root (recursive, sorted by path). False when root is not a
// readable folder.
bool scan_corpus(const std::string& root, std::vector<CorpusFile>* files, std::string* error);

// cfg/*_label.txt contents by relative path; one per load, shared by its clips.
using LabelLists = std::map<std::string, std::vector<std::string>>;

// Reads the labels for one clip. Missing label files leave content/style
// empty; malformed ones add a warning.
ClipInfo read_clip_info(const std::string& root, const CorpusFile& file, LabelLists* lists,
                        std::vector<std::string>* warnings);

// Size and modification time (ns since the Unix epoch) from stat(2); the one
// clock both the scan and the cache check use.
bool stat_file(const std::string& path, uint64_t* size, int64_t* mtime_ns);

bool read_whole_file(const std::string& path, std::string* out, std::string* error);

}  // namespace mofa

// The corpus cache file: every clip and label of a corpus in one binary file,
// with the (path, size, mtime, content hash) of each input so a load can tell
// whether it is still current. Layout (little-endian):
//   "MOFACRP\0" u32 version u64 payload_size u64 payload_hash | payload
// The payload is bounds-checked on read; any mismatch means "rebuild".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/corpus.h"

namespace mofa {

struct CacheInput {
  std::string rel_path;
  uint64_t size = 0;
  int64_t mtime_ns = 0;
  uint64_t hash = 0;  // content_hash of the file's bytes
};

// Writes atomically (temporary file, then rename), creating folders.
bool write_corpus_cache(const std::string& path, const std::vector<CacheInput>& inputs, const Corpus& corpus,
                        std::string* error);
// False with *error for a missing, truncated, corrupt or other-version file.
bool read_corpus_cache(const std::string& path, std::vector<CacheInput>* inputs, Corpus* corpus,
                       std::string* error);

}  // namespace mofa

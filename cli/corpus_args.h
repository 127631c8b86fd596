// The corpus options shared by `mofa data ...` and `mofa bench data`.
#pragma once

#include <string>

#include "args.h"
#include "data/corpus.h"

namespace mofa::cli {

// --root DIR (or another flag's name; default: default_corpus_root()), --no-cache.
inline CorpusOptions corpus_options(const Args& args, const char* root_flag = "root") {
  CorpusOptions o;
  o.root = args.get(root_flag, default_corpus_root());
  if (!args.has("no-cache")) o.cache_path = default_cache_path(o.root);
  return o;
}

}  // namespace mofa::cli

// The corpus options shared by `mofa data ...` and `mofa bench data`.
#pragma once

#include <string>

#include "args.h"
#include "data/corpus.h"

namespace mofa::cli {

// --root DIR (default: default_corpus_root()), --no-cache.
inline CorpusOptions corpus_options(const Args& args) {
  CorpusOptions o;
  o.root = args.get("root", default_corpus_root());
  if (!args.has("no-cache")) o.cache_path = default_cache_path(o.root);
  return o;
}

}  // namespace mofa::cli

#include "data/split.h"

namespace mofa {

// FNV-1a with a final avalanche: fixed forever, because trained models and
// reported results depend on which clips were held out.
Split split_of(const std::string& rel_path, double val_fraction, uint64_t seed) {
  uint64_t h = 0xcbf29ce484222325ULL ^ seed;
  for (unsigned char c : rel_path) h = (h ^ c) * 0x100000001b3ULL;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  const double u = static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
  return u < val_fraction ? Split::kVal : Split::kTrain;
}

const char* split_name(Split s) { return s == Split::kVal ? "val" : "train"; }

}  // namespace mofa

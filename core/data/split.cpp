#include "data/split.h"

#include "data/content_hash.h"

namespace mofa {

Split split_of(const std::string& rel_path, double val_fraction, uint64_t seed) {
  const uint64_t h = content_hash(rel_path.data(), rel_path.size(), seed ^ 0x5851f42d4c957f2dULL);
  const double u = static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
  return u < val_fraction ? Split::kVal : Split::kTrain;
}

const char* split_name(Split s) { return s == Split::kVal ? "val" : "train"; }

}  // namespace mofa

// The trainer's CPU-side random numbers: one std::mt19937_64 (whose output
// sequence the standard fixes) and draws written out here, because the
// std:: distributions differ between standard libraries. Together with the
// engine's text state in the checkpoint this makes a resumed run draw the
// same batches as an uninterrupted one.
#pragma once

#include <cstdint>
#include <random>

namespace mofa {

using TrainRng = std::mt19937_64;

// Uniform integer in [lo, hi] (lo <= hi), by rejection so every value is
// equally likely.
inline int64_t uniform_int(TrainRng& rng, int64_t lo, int64_t hi) {
  const uint64_t range = static_cast<uint64_t>(hi - lo) + 1;
  if (range == 0) return static_cast<int64_t>(rng());  // the full 64-bit range
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t r;
  do {
    r = rng();
  } while (r >= limit);
  return lo + static_cast<int64_t>(r % range);
}

// Uniform double in [0, 1) from the top 53 bits.
inline double uniform01(TrainRng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace mofa

// 64-bit content hash for cache keys: fast, not cryptographic. Collisions
// only cost a stale cache, never memory safety. Free to change: nothing
// persistent but caches (which a changed hash merely rebuilds) depends on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace mofa {

inline uint64_t hash_mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

// Four independent lanes of 8 bytes, so the multiplies pipeline (~10 GB/s);
// the cache check hashes the whole 140 MB cache payload on every load.
inline uint64_t content_hash(const void* data, size_t size, uint64_t seed = 0x9e3779b97f4a7c15ULL) {
  constexpr uint64_t kP1 = 0x9e3779b185ebca87ULL, kP2 = 0xc2b2ae3d27d4eb4fULL;
  const unsigned char* p = static_cast<const unsigned char*>(data);
  uint64_t lane[4] = {seed + kP1, seed ^ kP2, seed - kP1, ~seed};
  size_t i = 0;
  for (; i + 32 <= size; i += 32) {
    for (int k = 0; k < 4; ++k) {
      uint64_t w;
      std::memcpy(&w, p + i + 8 * k, 8);
      lane[k] = (lane[k] ^ (w * kP2)) * kP1;
      lane[k] ^= lane[k] >> 29;
    }
  }
  uint64_t h = size * kP1;
  for (int k = 0; k < 4; ++k) h = hash_mix(h ^ hash_mix(lane[k]));
  for (; i + 8 <= size; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = hash_mix(h ^ w);
  }
  uint64_t tail = 0;
  std::memcpy(&tail, p + i, size - i);
  return hash_mix(h ^ hash_mix(tail ^ 0x1b873593));
}

}  // namespace mofa

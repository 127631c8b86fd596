// 64-bit content hash for cache keys: fast (8 bytes a step), not
// cryptographic. Collisions only cost a stale cache, never memory safety.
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

inline uint64_t content_hash(const void* data, size_t size, uint64_t seed = 0x9e3779b97f4a7c15ULL) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  uint64_t h = seed ^ (size * 0x87c37b91114253d5ULL);
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ hash_mix(w)) * 0x4cf5ad432745937fULL + 0x52dce729;
  }
  uint64_t tail = 0;
  std::memcpy(&tail, p + i, size - i);
  return hash_mix(h ^ hash_mix(tail ^ 0x1b873593));
}

}  // namespace mofa

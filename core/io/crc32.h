// CRC-32 as zlib, PNG and our model file use it (reflected 0xEDB88320, init
// and final xor 0xFFFFFFFF), so any tool can check our files.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mofa {

// Chain by passing the previous result as `crc`.
uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

}  // namespace mofa

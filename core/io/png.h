// A minimal PNG writer: 8-bit RGB, no interlace, one IDAT whose zlib
// stream is deflate with the fixed Huffman codes and a greedy LZ77 (plots
// are mostly flat colour, which this packs to a few KB). No zlib needed.
// Layout per the PNG spec (ISO/IEC 15948) and RFC 1950/1951.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mofa {

uint32_t adler32(const uint8_t* data, size_t size);

// A complete zlib stream (RFC 1950) of `data`.
std::vector<uint8_t> zlib_compress(const uint8_t* data, size_t size);

// rgb: width * height * 3 bytes, rows top to bottom.
std::vector<uint8_t> encode_png_rgb(int width, int height, const std::vector<uint8_t>& rgb);
// Atomic like the model file: a temporary file renamed over `path`.
bool write_png_rgb(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb,
                   std::string* error);

}  // namespace mofa

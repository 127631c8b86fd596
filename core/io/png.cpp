#include "io/png.h"

#include "io/crc32.h"
#include "io/file_io.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdio>
#include <filesystem>

namespace mofa {
namespace {

// Deflate writes bits least significant first (RFC 1951 3.1.1).
class BitWriter {
 public:
  void bits(uint32_t value, int count) {
    for (int i = 0; i < count; ++i) {
      acc_ |= ((value >> i) & 1u) << fill_;
      if (++fill_ == 8) flush_byte();
    }
  }
  // Huffman codes go most significant bit first.
  void code(uint32_t code, int length) {
    for (int i = length - 1; i >= 0; --i) bits((code >> i) & 1u, 1);
  }
  std::vector<uint8_t> finish() {
    if (fill_ > 0) flush_byte();
    return std::move(out_);
  }

 private:
  void flush_byte() {
    out_.push_back(static_cast<uint8_t>(acc_));
    acc_ = 0;
    fill_ = 0;
  }
  std::vector<uint8_t> out_;
  uint32_t acc_ = 0;
  int fill_ = 0;
};

// The fixed literal/length code (RFC 1951 3.2.6).
void put_literal_length(BitWriter& w, int symbol) {
  if (symbol < 144)
    w.code(0x30 + symbol, 8);
  else if (symbol < 256)
    w.code(0x190 + (symbol - 144), 9);
  else if (symbol < 280)
    w.code(symbol - 256, 7);
  else
    w.code(0xC0 + (symbol - 280), 8);
}

constexpr int kLengthBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                 31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr int kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                  2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr int kDistBase[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                               33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                               1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr int kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

void put_match(BitWriter& w, int length, int distance) {
  int l = 28;
  while (kLengthBase[l] > length) --l;
  put_literal_length(w, 257 + l);
  w.bits(length - kLengthBase[l], kLengthExtra[l]);
  int d = 29;
  while (kDistBase[d] > distance) --d;
  w.code(d, 5);  // fixed distance codes: 5 bits, the code itself
  w.bits(distance - kDistBase[d], kDistExtra[d]);
}

void put_u32_be(std::vector<uint8_t>* out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<uint8_t>(v >> s));
}

void put_chunk(std::vector<uint8_t>* out, const char type[4], const std::vector<uint8_t>& data) {
  put_u32_be(out, static_cast<uint32_t>(data.size()));
  const size_t type_at = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data.begin(), data.end());
  put_u32_be(out, crc32(out->data() + type_at, 4 + data.size()));  // over type and data
}

}  // namespace

uint32_t adler32(const uint8_t* data, size_t size) {
  uint32_t a = 1, b = 0;
  for (size_t i = 0; i < size; ++i) {
    a = (a + data[i]) % 65521;
    b = (b + a) % 65521;
  }
  return (b << 16) | a;
}

std::vector<uint8_t> zlib_compress(const uint8_t* data, size_t size) {
  constexpr int kWindow = 32768, kMinMatch = 3, kMaxMatch = 258, kHashBits = 15;
  BitWriter w;
  w.bits(1, 1);  // BFINAL: one block
  w.bits(1, 2);  // BTYPE 01: fixed Huffman codes
  // Greedy LZ77 with one candidate per 3-byte hash: enough for flat colour.
  std::vector<int64_t> head(size_t{1} << kHashBits, -1);
  auto hash = [&](size_t i) {
    const uint32_t v = data[i] | (data[i + 1] << 8) | (data[i + 2] << 16);
    return (v * 2654435761u) >> (32 - kHashBits);
  };
  size_t i = 0;
  while (i < size) {
    int best = 0;
    size_t best_from = 0;
    if (i + kMinMatch <= size) {
      const uint32_t h = hash(i);
      const int64_t cand = head[h];
      head[h] = static_cast<int64_t>(i);
      if (cand >= 0 && i - cand <= kWindow) {
        const size_t limit = std::min<size_t>(kMaxMatch, size - i);
        size_t n = 0;
        while (n < limit && data[cand + n] == data[i + n]) ++n;
        if (n >= kMinMatch) best = static_cast<int>(n), best_from = static_cast<size_t>(cand);
      }
    }
    if (best > 0) {
      put_match(w, best, static_cast<int>(i - best_from));
      // Index the skipped positions too, so the next runs find recent matches.
      for (size_t k = i + 1; k < i + best && k + kMinMatch <= size; ++k)
        head[hash(k)] = static_cast<int64_t>(k);
      i += best;
    } else {
      put_literal_length(w, data[i]);
      ++i;
    }
  }
  put_literal_length(w, 256);  // end of block
  std::vector<uint8_t> body = w.finish();
  std::vector<uint8_t> out;
  out.reserve(body.size() + 6);
  out.push_back(0x78);  // CMF: deflate, 32K window
  out.push_back(0x01);  // FLG: check bits, "fastest"
  out.insert(out.end(), body.begin(), body.end());
  put_u32_be(&out, adler32(data, size));
  return out;
}

std::vector<uint8_t> encode_png_rgb(int width, int height, const std::vector<uint8_t>& rgb) {
  assert(width > 0 && height > 0 && rgb.size() == static_cast<size_t>(width) * height * 3);
  const size_t row = static_cast<size_t>(width) * 3;
  std::vector<uint8_t> raw;
  raw.reserve((row + 1) * height);
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);  // filter type None; LZ77 already packs flat runs
    raw.insert(raw.end(), rgb.begin() + y * row, rgb.begin() + (y + 1) * row);
  }
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  put_u32_be(&ihdr, static_cast<uint32_t>(width));
  put_u32_be(&ihdr, static_cast<uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, truecolour, deflate, adaptive filters, no interlace
  put_chunk(&png, "IHDR", ihdr);
  put_chunk(&png, "IDAT", zlib_compress(raw.data(), raw.size()));
  put_chunk(&png, "IEND", {});
  return png;
}

bool write_png_rgb(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb,
                   std::string* error) {
  const std::vector<uint8_t> png = encode_png_rgb(width, height, rgb);
  return write_file_atomic(path, std::string(png.begin(), png.end()), error);
}

}  // namespace mofa

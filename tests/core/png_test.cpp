// The PNG writer (checked by decoding it: chunk CRCs, IHDR, and the zlib
// stream inflated by a small fixed-Huffman inflater written here from RFC
// 1951), the plot renderer and the loss CSV.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "train/loss_log.h"
#include "io/plot.h"
#include "io/crc32.h"
#include "io/png.h"

namespace mofa {
namespace {

uint32_t be32(const uint8_t* p) { return (uint32_t(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; }

// Inflates stored and fixed-Huffman blocks (what our writer emits); false on
// anything else or malformed input.
class Inflater {
 public:
  Inflater(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool run(std::vector<uint8_t>* out) {
    for (;;) {
      const int final_block = bits(1), type = bits(2);
      if (bad_) return false;
      if (type == 0) {
        pos_bit_ = (pos_bit_ + 7) / 8 * 8;
        const size_t at = pos_bit_ / 8;
        if (at + 4 > size_) return false;
        const int len = data_[at] | (data_[at + 1] << 8);
        if (at + 4 + len > size_) return false;
        out->insert(out->end(), data_ + at + 4, data_ + at + 4 + len);
        pos_bit_ += (4 + len) * 8;
      } else if (type == 1) {
        for (;;) {
          const int sym = literal();
          if (bad_ || sym < 0) return false;
          if (sym < 256) {
            out->push_back(static_cast<uint8_t>(sym));
            continue;
          }
          if (sym == 256) break;
          static const int base[] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                     31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
          static const int extra[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
          static const int dbase[] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                      33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                      1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
          static const int dextra[] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                       6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
          if (sym > 285) return false;
          const int len = base[sym - 257] + bits(extra[sym - 257]);
          const int dcode = reversed(5);
          if (dcode > 29) return false;
          const size_t dist = dbase[dcode] + bits(dextra[dcode]);
          if (bad_ || dist > out->size()) return false;
          for (int i = 0; i < len; ++i) out->push_back((*out)[out->size() - dist]);
        }
      } else {
        return false;
      }
      if (final_block) return true;
    }
  }
  size_t consumed_bytes() const { return (pos_bit_ + 7) / 8; }

 private:
  int bits(int n) {
    int v = 0;
    for (int i = 0; i < n; ++i) {
      if (pos_bit_ / 8 >= size_) return bad_ = true, 0;
      v |= ((data_[pos_bit_ / 8] >> (pos_bit_ % 8)) & 1) << i;
      ++pos_bit_;
    }
    return v;
  }
  // A Huffman code: most significant bit first.
  int reversed(int n) {
    int v = 0;
    for (int i = 0; i < n; ++i) v = (v << 1) | bits(1);
    return v;
  }
  int literal() {
    int code = reversed(7);
    if (code <= 0x17) return 256 + code;  // 7 bits: 256..279
    code = (code << 1) | bits(1);
    if (code >= 0x30 && code <= 0xBF) return code - 0x30;  // 8 bits: 0..143
    if (code >= 0xC0 && code <= 0xC7) return 280 + code - 0xC0;
    code = (code << 1) | bits(1);
    if (code >= 0x190 && code <= 0x1FF) return 144 + code - 0x190;  // 9 bits
    return -1;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_bit_ = 0;
  bool bad_ = false;
};

struct Decoded {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

// Checks every chunk's CRC and the structure; fills *out from IHDR and IDAT.
void decode_png(const std::vector<uint8_t>& png, Decoded* out) {
  ASSERT_GE(png.size(), 8u + 25 + 12);
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  ASSERT_EQ(std::memcmp(png.data(), sig, 8), 0);
  size_t at = 8;
  std::vector<std::string> order;
  std::vector<uint8_t> idat;
  while (at < png.size()) {
    ASSERT_LE(at + 12, png.size());
    const uint32_t len = be32(&png[at]);
    ASSERT_LE(at + 12 + len, png.size());
    const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
    EXPECT_EQ(be32(&png[at + 8 + len]), crc32(&png[at + 4], 4 + len)) << type;
    const uint8_t* data = &png[at + 8];
    if (type == "IHDR") {
      ASSERT_EQ(len, 13u);
      out->width = static_cast<int>(be32(data));
      out->height = static_cast<int>(be32(data + 4));
      EXPECT_EQ(data[8], 8);   // bit depth
      EXPECT_EQ(data[9], 2);   // truecolour
      EXPECT_EQ(data[10], 0);  // deflate
      EXPECT_EQ(data[11], 0);  // adaptive filtering
      EXPECT_EQ(data[12], 0);  // no interlace
    }
    if (type == "IDAT") idat.insert(idat.end(), data, data + len);
    order.push_back(type);
    at += 12 + len;
  }
  ASSERT_EQ(at, png.size());
  ASSERT_GE(order.size(), 3u);
  EXPECT_EQ(order.front(), "IHDR");
  EXPECT_EQ(order.back(), "IEND");
  // zlib: header check bits, deflate body, Adler-32 of the inflated bytes.
  ASSERT_GE(idat.size(), 6u);
  EXPECT_EQ((idat[0] & 0x0F), 8);
  EXPECT_EQ(((idat[0] << 8) | idat[1]) % 31, 0);
  std::vector<uint8_t> raw;
  Inflater inflater(idat.data() + 2, idat.size() - 2);
  ASSERT_TRUE(inflater.run(&raw));
  ASSERT_EQ(inflater.consumed_bytes() + 2 + 4, idat.size());
  EXPECT_EQ(be32(&idat[idat.size() - 4]), adler32(raw.data(), raw.size()));
  const size_t row = static_cast<size_t>(out->width) * 3;
  ASSERT_EQ(raw.size(), (row + 1) * out->height);
  for (int y = 0; y < out->height; ++y) {
    ASSERT_EQ(raw[y * (row + 1)], 0) << "filter type";
    out->rgb.insert(out->rgb.end(), raw.begin() + y * (row + 1) + 1, raw.begin() + (y + 1) * (row + 1));
  }
}

TEST(TrainPng, Crc32AndAdler32KnownValues) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);  // the standard check value
  EXPECT_EQ(adler32(reinterpret_cast<const uint8_t*>("Wikipedia"), 9), 0x11E60398u);
  // The IEND chunk's CRC every PNG ends with.
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>("IEND"), 4), 0xAE426082u);
}

TEST(TrainPng, WritesAValidPngThatDecodesToThePixels) {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{37, 19}, std::pair{300, 200}}) {
    std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
    uint32_t s = 1;
    for (size_t i = 0; i < rgb.size(); ++i) {
      // Flat areas (long matches) next to noise (literals).
      s = s * 1664525u + 1013904223u;
      rgb[i] = (i / 3) % 97 < 50 ? static_cast<uint8_t>(i % 3 * 80) : static_cast<uint8_t>(s >> 24);
    }
    Decoded d;
    decode_png(encode_png_rgb(w, h, rgb), &d);
    if (HasFatalFailure()) return;
    EXPECT_EQ(d.width, w);
    EXPECT_EQ(d.height, h);
    EXPECT_EQ(d.rgb, rgb);
  }
  // A long run of one byte: the greedy matcher's overlapping copies.
  const std::vector<uint8_t> white(640 * 3 * 400, 255);
  const std::vector<uint8_t> png = encode_png_rgb(640, 400, white);
  EXPECT_LT(png.size(), 10000u);
  Decoded d;
  decode_png(png, &d);
  EXPECT_EQ(d.rgb, white);
}

TEST(TrainPng, LossPlotIsAValidPng) {
  std::vector<LossRow> rows;
  for (int i = 1; i <= 30; ++i) {
    LossRow r;
    r.step = i * 100;
    r.train.total = 5.0 / i;
    r.val.total = 6.0 / std::sqrt(double(i));
    r.has_val = i % 2 == 0;
    rows.push_back(r);
  }
  const auto path =
      std::filesystem::temp_directory_path() / ("mofa_plot_" + std::to_string(::getpid()) + ".png");
  std::string error;
  ASSERT_TRUE(write_loss_plot(path.string(), rows, &error)) << error;
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  Decoded d;
  decode_png(png, &d);
  if (HasFatalFailure()) return;
  EXPECT_EQ(d.width, PlotOptions{}.width);
  // Both curve colours are drawn.
  auto has = [&](Rgb c) {
    for (size_t i = 0; i + 2 < d.rgb.size(); i += 3) {
      if (d.rgb[i] == c.r && d.rgb[i + 1] == c.g && d.rgb[i + 2] == c.b) return true;
    }
    return false;
  };
  EXPECT_TRUE(has({31, 119, 180}));
  EXPECT_TRUE(has({230, 85, 13}));
  EXPECT_EQ(tick_label(1e-3), "1e-3");
  EXPECT_EQ(tick_label(1500), "1.5k");
  EXPECT_EQ(tick_label(0.5), "0.5");
}

TEST(TrainLossLog, CsvRoundTripsAndResumeDropsRowsAfterTheCheckpoint) {
  const auto path =
      std::filesystem::temp_directory_path() / ("mofa_losses_" + std::to_string(::getpid()) + ".csv");
  std::string error;
  LossLog log;
  ASSERT_TRUE(log.open(path.string(), -1, &error)) << error;
  for (int i = 1; i <= 5; ++i) {
    LossRow r;
    r.step = i * 10;
    r.samples = i * 640;
    r.wall_s = i * 1.5;
    r.lr = 1e-4 / i;
    r.train.rot = 0.1 * i, r.train.total = 1.0 / i;
    r.has_val = i != 3;
    r.val.total = 2.0 / i, r.val.joint = 1e-3;
    ASSERT_TRUE(log.append(r, &error)) << error;
  }
  LossLog resumed;
  ASSERT_TRUE(resumed.open(path.string(), 30, &error)) << error;  // the checkpoint was at step 30
  ASSERT_EQ(resumed.rows().size(), 3u);
  EXPECT_EQ(resumed.rows()[1].step, 20);
  EXPECT_EQ(resumed.rows()[1].samples, 1280);
  EXPECT_DOUBLE_EQ(resumed.rows()[1].train.total, 0.5);
  EXPECT_DOUBLE_EQ(resumed.rows()[1].val.joint, 1e-3);
  EXPECT_FALSE(resumed.rows()[2].has_val);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, loss_csv_header());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mofa

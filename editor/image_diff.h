// Screenshot comparison for the golden-image tests: per-pixel tolerance
// and the share of pixels beyond it. No GL.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mofa {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // rows top to bottom
};

// PNG (any bit depth stb_image reads) -> RGB. False with *error naming the file.
bool read_png_rgb(const std::string& path, RgbImage* out, std::string* error);

// Side of the blocks ImageDiff::densest_block counts over: any patch of
// twice this side covers one whole aligned block.
constexpr int kDiffBlock = 8;

struct ImageDiff {
  bool same_size = false;
  double differing_share = 1.0;  // pixels with some channel off by more than the tolerance
  // The most differing pixels in one aligned kDiffBlock square: rendering
  // noise scatters over edges, a real change (a moved panel, a missing
  // bone) fills a block, however small a share of the image it is.
  int densest_block = kDiffBlock * kDiffBlock;
  int max_channel_diff = 255;
  RgbImage diff;  // the actual image darkened, differing pixels in red
};

ImageDiff compare_images(const RgbImage& actual, const RgbImage& expected, int tolerance);

}  // namespace mofa

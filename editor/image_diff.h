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

struct ImageDiff {
  bool same_size = false;
  double differing_share = 1.0;  // pixels with some channel off by more than the tolerance
  int max_channel_diff = 255;
  RgbImage diff;  // the actual image darkened, differing pixels in red
};

ImageDiff compare_images(const RgbImage& actual, const RgbImage& expected, int tolerance);

}  // namespace mofa

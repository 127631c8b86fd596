#include "image_diff.h"

#include <stb/stb_image.h>  // implemented in Debian's libstb, which ImGui's .pc file links

#include <algorithm>
#include <cstdlib>

namespace mofa {

bool read_png_rgb(const std::string& path, RgbImage* out, std::string* error) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
  if (!data) {
    *error = path + ": cannot read PNG (" + (stbi_failure_reason() ? stbi_failure_reason() : "unknown") + ")";
    return false;
  }
  out->width = w;
  out->height = h;
  out->rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
  stbi_image_free(data);
  return true;
}

ImageDiff compare_images(const RgbImage& a, const RgbImage& e, int tolerance) {
  ImageDiff d;
  d.same_size = a.width == e.width && a.height == e.height && a.rgb.size() == e.rgb.size();
  if (!d.same_size) return d;
  d.diff = a;
  size_t differing = 0;
  int worst = 0;
  const size_t n = static_cast<size_t>(a.width) * a.height;
  const int bw = (a.width + kDiffBlock - 1) / kDiffBlock, bh = (a.height + kDiffBlock - 1) / kDiffBlock;
  std::vector<int> blocks(static_cast<size_t>(bw) * bh, 0);
  for (size_t i = 0; i < n; ++i) {
    int m = 0;
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(a.rgb[3 * i + c] - e.rgb[3 * i + c]));
    worst = std::max(worst, m);
    uint8_t* px = &d.diff.rgb[3 * i];
    if (m > tolerance) {
      ++differing;
      const int x = static_cast<int>(i % a.width), y = static_cast<int>(i / a.width);
      ++blocks[static_cast<size_t>(y / kDiffBlock) * bw + x / kDiffBlock];
      px[0] = 255, px[1] = 0, px[2] = 0;
    } else {
      for (int c = 0; c < 3; ++c) px[c] = static_cast<uint8_t>(px[c] / 4);
    }
  }
  d.max_channel_diff = worst;
  d.densest_block = blocks.empty() ? 0 : *std::max_element(blocks.begin(), blocks.end());
  d.differing_share = n ? static_cast<double>(differing) / n : 0.0;
  return d;
}

}  // namespace mofa

// libFuzzer target for the BVH reader: any bytes must give either a document
// that satisfies the parser's own invariants or a "FILE:LINE: message" error,
// and never a crash, hang or oversized allocation (run with -rss_limit_mb).
// A document that parses is built into a clip; a clip that builds is
// written as BVH and read back with the same joints, frames and rate.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "bvh/bvh.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

void check_document(const mofa::BvhDocument& doc) {
  check(!doc.joints.empty());
  check(doc.num_frames >= 0 && doc.num_channels >= 0);
  check(doc.values.size() == static_cast<size_t>(doc.num_frames) * static_cast<size_t>(doc.num_channels));
  check(std::isfinite(doc.frame_time) && doc.frame_time > 0.0);
  for (float v : doc.values) check(std::isfinite(v));
  int column = 0;
  for (size_t j = 0; j < doc.joints.size(); ++j) {
    const mofa::BvhJoint& joint = doc.joints[j];
    check(j == 0 ? joint.parent == -1 : joint.parent >= 0 && joint.parent < static_cast<int>(j));
    const size_t n = joint.channels.size();
    check(n == 0 || n == 3 || n == 6);
    check(joint.first_channel == column);
    column += static_cast<int>(n);
  }
  check(column == doc.num_channels);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mofa::BvhDocument doc;
  std::string error;
  if (mofa::parse_bvh(text, "fuzz.bvh", &doc, &error)) {
    check_document(doc);
    mofa::Clip clip;
    if (mofa::clip_from_bvh(doc, "fuzz.bvh", &clip, &error)) {
      mofa::BvhDocument again;
      mofa::Clip back;
      check(mofa::parse_bvh(mofa::bvh_text(clip), "again.bvh", &again, &error));
      check_document(again);
      check(mofa::clip_from_bvh(again, "again.bvh", &back, &error));
      check(back.num_joints() == clip.num_joints() && back.num_frames == clip.num_frames);
      check(std::fabs(back.fps - clip.fps) <= 1e-3 * clip.fps);
    } else {
      check(error.compare(0, 9, "fuzz.bvh:") == 0 && error.find('\n') == std::string::npos);
    }
  } else {
    check(error.compare(0, 9, "fuzz.bvh:") == 0 && error.find('\n') == std::string::npos);
  }
  return 0;
}

// What the editor draws over the display clip (foot contacts, the metrics
// line and curves), derived from the document and kept until the clip, its
// keys or its path change, so a frame does not measure the clip again.
#pragma once

#include <vector>

#include "clip/contacts.h"
#include "document/document_data.h"
#include "eval/clip_metrics.h"

namespace mofa {

class ClipOverlays {
 public:
  // The display clip's foot contacts: the model's own for the generated
  // clip (locked or not: the same frames) when it gave any, else the
  // velocity rule's. Null without a clip of two frames or more.
  const FootContacts* contacts(const DocumentData& d);
  // The display clip against the document's keys and path
  // (eval/clip_metrics.h). Keys and path are measured only when the clip
  // runs at the document's rate (a 30 fps reference has other frame numbers).
  const ClipMetrics* metrics(const DocumentData& d);

 private:
  const Clip* contacts_clip_ = nullptr;
  bool contacts_ok_ = false;
  FootContacts contacts_;
  const Clip* metrics_clip_ = nullptr;
  std::vector<Keyframe> metrics_keys_;
  std::vector<PathPoint> metrics_path_;
  bool metrics_ok_ = false;
  ClipMetrics metrics_;
};

}  // namespace mofa

#include "document/clip_overlays.h"

#include <cmath>
#include <string>

#include "clip/foot_lock.h"
#include "document/edits.h"

namespace mofa {

const FootContacts* ClipOverlays::contacts(const DocumentData& d) {
  const Clip* c = d.display_clip();
  if (c != contacts_clip_) {
    contacts_clip_ = c;
    std::string error;
    const std::vector<float> none;
    const std::vector<float>& p = c && c != d.reference.get() ? d.generated_contacts : none;
    contacts_ok_ = c && c->num_frames > 1 && generated_contacts(*c, p, &contacts_, &error);
  }
  return contacts_ok_ ? &contacts_ : nullptr;
}

const ClipMetrics* ClipOverlays::metrics(const DocumentData& d) {
  const Clip* c = d.display_clip();
  std::vector<PathPoint> path = model_path(d);
  if (c != metrics_clip_ || !(d.keys == metrics_keys_) || !(path == metrics_path_)) {
    metrics_clip_ = c;
    metrics_keys_ = d.keys;
    metrics_path_ = std::move(path);
    metrics_ok_ = c && c->num_frames > 1;
    if (metrics_ok_) {
      const bool same_rate = std::fabs(c->fps - d.settings.fps) < 1e-3f;
      metrics_ = measure_clip(*c, same_rate ? d.keys : std::vector<Keyframe>{},
                              same_rate ? metrics_path_ : std::vector<PathPoint>{});
    }
  }
  return metrics_ok_ ? &metrics_ : nullptr;
}

}  // namespace mofa

#include "train/train_data.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "clip/clip_ops.h"
#include "data/split.h"

namespace mofa {
namespace {

bool same_layout(const Skeleton& a, const Skeleton& b) {
  return a.names == b.names && a.parents == b.parents;
}

// Largest bone offset difference, root excluded: FK places the root at the
// clip's root position, never at its rest offset.
float offset_difference(const Skeleton& a, const Skeleton& b) {
  float d = 0.0f;
  for (int j = 1; j < a.num_joints(); ++j) d = std::max(d, glm::length(a.offsets[j] - b.offsets[j]));
  return d;
}

}  // namespace

nlohmann::json TrainData::summary() const {
  return {{"clips", clips.size()},
          {"train_hq", hq.size()},
          {"train_lq", lq.size()},
          {"val", val.size()},
          {"low_marked", low_marked},
          {"degraded", degraded},
          {"dl", dl},
          {"mirrored", mirrored},
          {"mirror_failed", mirror_failed},
          {"skipped", skipped},
          {"max_offset_diff_cm", max_offset_diff_cm}};
}

bool parse_dl_mode(const std::string& text, TrainDataOptions::DlMode* out) {
  using M = TrainDataOptions::DlMode;
  if (text == "drop") return *out = M::kDrop, true;
  if (text == "high") return *out = M::kHigh, true;
  if (text == "low") return *out = M::kLow, true;
  return false;
}

const char* dl_mode_name(TrainDataOptions::DlMode mode) {
  using M = TrainDataOptions::DlMode;
  return mode == M::kDrop ? "drop" : mode == M::kHigh ? "high" : "low";
}

bool build_train_data(const Corpus& corpus, const TrainDataOptions& options, TrainData* out,
                      std::string* error) {
  TrainData d;
  // Train clips first so the reference skeleton is the first train clip's
  // whatever the path order; val clips then keep their corpus order.
  std::vector<size_t> train_ids, val_ids;
  for (size_t i = 0; i < corpus.clips.size(); ++i) {
    (split_of(corpus.infos[i].path) == Split::kTrain ? train_ids : val_ids).push_back(i);
  }
  if (train_ids.empty()) return *error = "no training clips in " + corpus.root, false;
  d.skeleton = corpus.clips[train_ids[0]].skeleton;

  struct Pending {
    size_t corpus_index;
    Split split;
  };
  std::vector<Pending> order;
  for (size_t i : train_ids) order.push_back({i, Split::kTrain});
  for (size_t i : val_ids) order.push_back({i, Split::kVal});

  std::vector<int> train_clip_ids;  // indices into d.clips of the original train clips
  std::vector<char> is_high;        // [clip]
  std::vector<int> original;        // [clip]: the clip a mirrored copy was made from, else itself
  for (const Pending& p : order) {
    const Clip& source = corpus.clips[p.corpus_index];
    const ClipInfo& info = corpus.infos[p.corpus_index];
    if (!same_layout(source.skeleton, d.skeleton)) {
      d.warnings.push_back(info.path + ": skipped, its joints differ from the reference skeleton's");
      ++d.skipped;
      continue;
    }
    Clip clip = source.fps == kModelFps ? source : resample(source, kModelFps);
    if (clip.num_frames < options.min_frames) {
      d.warnings.push_back(info.path + ": skipped, " + std::to_string(clip.num_frames) + " frames at 20 fps");
      ++d.skipped;
      continue;
    }
    const int id = static_cast<int>(d.clips.size());
    if (p.split == Split::kTrain) {
      const float diff = offset_difference(clip.skeleton, d.skeleton);
      if (diff > d.max_offset_diff_cm) d.max_offset_diff_cm = diff, d.max_offset_diff_clip = info.path;
      train_clip_ids.push_back(id);
      (info.quality == Quality::kHigh ? d.hq : d.lq).push_back({id, info.quality, 0});
      d.low_marked += info.quality == Quality::kLow;
    } else {
      d.val.push_back({id, info.quality, 0});
    }
    d.clips.push_back(std::move(clip));
    d.paths.push_back(info.path);
    is_high.push_back(info.quality == Quality::kHigh);
    original.push_back(id);
  }
  if (d.hq.empty() && d.lq.empty()) return *error = "no usable training clips in " + corpus.root, false;

  if (options.mirror) {
    std::map<std::string, int> failures;  // one warning per distinct reason
    const size_t originals = train_clip_ids.size();
    for (size_t k = 0; k < originals; ++k) {
      const int id = train_clip_ids[k];
      Clip copy = d.clips[id];
      std::string why;
      if (!mirror(&copy, &why)) {
        ++d.mirror_failed;
        if (failures[why]++ == 0) d.warnings.push_back(d.paths[id] + ": not mirrored: " + why);
        continue;
      }
      // The copy's quality is its original's.
      const bool high = is_high[id];
      const int mid = static_cast<int>(d.clips.size());
      d.clips.push_back(std::move(copy));
      d.paths.push_back(d.paths[id] + "+mirror");
      original.push_back(id);
      (high ? d.hq : d.lq).push_back({mid, high ? Quality::kHigh : Quality::kLow, 0});
      ++d.mirrored;
    }
    for (const auto& [why, n] : failures) {
      if (n > 1) d.warnings.push_back(std::to_string(n) + " clips not mirrored: " + why);
    }
  }

  if (options.dl_share > 0) {
    // A fixed seed apart from the train/val split's, so D_l is a share of the train side.
    constexpr uint64_t kDlSeed = 0xD1;
    std::vector<TrainSource> hq;
    for (TrainSource s : d.hq) {
      if (split_of(d.paths[original[s.clip]], options.dl_share, kDlSeed) != Split::kVal) {
        hq.push_back(s);
        continue;
      }
      ++d.dl;
      if (options.dl_mode == TrainDataOptions::DlMode::kDrop) continue;
      s.degrade_seed = degrade_seed_of(s.clip);
      if (options.dl_mode == TrainDataOptions::DlMode::kHigh) {
        hq.push_back(s);
      } else {
        s.quality = Quality::kLow;
        d.lq.push_back(s);
      }
    }
    d.hq = std::move(hq);
    if (d.hq.empty()) return *error = "--dl-share leaves no high-quality training clip", false;
  }

  if (options.lq_degraded) {
    const size_t n = d.hq.size();
    for (size_t k = 0; k < n; ++k) {
      d.lq.push_back({d.hq[k].clip, Quality::kLow, degrade_seed_of(d.hq[k].clip)});
      ++d.degraded;
    }
  }

  if (options.compute_stats) {
    std::vector<const Clip*> stats_clips;
    for (const TrainSource& s : d.hq) stats_clips.push_back(&d.clips[s.clip]);
    // Without HQ clips (everything marked low) the local channels still need
    // statistics; the trajectory ones are then never used.
    if (stats_clips.empty()) {
      for (const TrainSource& s : d.lq) stats_clips.push_back(&d.clips[s.clip]);
    }
    d.stats = window_feature_stats(stats_clips, options.frames, options.stats_stride);
  }
  *out = std::move(d);
  return true;
}

}  // namespace mofa

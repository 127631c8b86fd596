// What a training run draws from: the corpus' clips at the model's rate,
// split into train and validation, the train side grown by mirrored copies,
// and the two QADT pools (high quality: trajectory trusted; low quality:
// local motion only). Also the normalisation statistics and the reference
// skeleton the losses' forward kinematics use.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/corpus.h"
#include "data/windows.h"

namespace mofa {

// One clip a window can be cut from. A degraded source is an HQ clip whose
// windows get degrade() with `degrade_seed` (0 = clean): a low-quality copy
// that costs no memory.
struct TrainSource {
  int clip = 0;  // index into TrainData::clips
  Quality quality = Quality::kHigh;
  uint64_t degrade_seed = 0;
};

struct TrainDataOptions {
  int frames = kWindowFrames;  // longest window
  bool mirror = true;          // add mirrored copies of the train clips
  // Degraded copies of the HQ train clips in the LQ pool. Off by default: at
  // a fixed budget they cost quality (docs/results.md "Base, MoFA and
  // QADT"), since they add no local motion the HQ pool lacks.
  bool lq_degraded = false;
  int stats_stride = 30;      // window_feature_stats stride (frames at kModelFps)
  bool compute_stats = true;  // false: the caller sets stats (a resumed run keeps its own)
  int min_frames = 8;         // shorter clips are skipped (too short for L_acc and keyframes)
  // The QADT study (paper Table 11): a dl_share of the HQ train clips (by a
  // hash of their path, mirrors with their original) become D_l, their roots
  // degraded, and are dropped (kDrop), kept as high quality (kHigh) or marked
  // low (kLow).
  double dl_share = 0.0;
  enum class DlMode { kDrop, kHigh, kLow } dl_mode = DlMode::kLow;
};

// "drop", "high", "low"; false for anything else.
bool parse_dl_mode(const std::string& text, TrainDataOptions::DlMode* out);
const char* dl_mode_name(TrainDataOptions::DlMode mode);

struct TrainData {
  Skeleton skeleton;               // the first train clip's: FK reference for L_joint and the foot loss
  std::vector<Clip> clips;         // at kModelFps; originals then mirrored copies
  std::vector<std::string> paths;  // [clip] corpus path, "+mirror" for copies
  std::vector<TrainSource> hq, lq, val;
  FeatureStats stats;
  std::vector<std::string> warnings;
  // Largest difference of any train clip's bone offsets (every joint but the
  // root, whose rest offset FK never uses) from the reference skeleton's
  // (cm), and the clip it is in: the losses use one skeleton.
  float max_offset_diff_cm = 0.0f;
  std::string max_offset_diff_clip;
  int low_marked = 0, degraded = 0, dl = 0, mirrored = 0, mirror_failed = 0, skipped = 0;

  // Counts for the log and the model file's training info.
  nlohmann::json summary() const;
};

// Builds everything from a loaded corpus (train/val by split_of(path),
// quality from the corpus' marks). False with *error when no usable train
// clip remains; clips with another joint layout than the first train clip,
// too-short clips and failed mirrors are skipped with a warning.
bool build_train_data(const Corpus& corpus, const TrainDataOptions& options, TrainData* out,
                      std::string* error);

// The LQ pool's degraded copy of `source`'s window: the seed of HQ clip i.
inline uint64_t degrade_seed_of(int clip) {
  return 0x9E3779B97F4A7C15ull * (static_cast<uint64_t>(clip) + 1);
}

}  // namespace mofa

// The frozen motion encoder behind FID (paper C.6.1): a small transformer
// that maps a window of motion to a 256-d feature, trained self-supervised
// (train/encoder_train.h, `mofa train-encoder`) and shipped in
// assets/models/motion-encoder.mofa. No LibTorch in this header.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa {

struct EncoderConfig {
  int joints = 21;
  int frames = 120;  // longest window
  int d_model = 128;
  int layers = 4;
  int heads = 4;
  int ff = 256;
  int features = 256;  // output size: what FID compares
};

nlohmann::json encoder_config_to_json(const EncoderConfig& c);
bool encoder_config_from_json(const nlohmann::json& j, EncoderConfig* out, std::string* error);

class MotionEncoder {
 public:
  // nullptr with *error naming the file when it is missing, corrupt or not an
  // encoder (config "kind" must be "motion-encoder").
  static std::unique_ptr<MotionEncoder> load(const std::string& path, std::string* error);
  ~MotionEncoder();
  MotionEncoder(const MotionEncoder&) = delete;
  MotionEncoder& operator=(const MotionEncoder&) = delete;

  const EncoderConfig& config() const;
  // One feature row per clip (canonicalised on its first frame here, cut to
  // config().frames): clips.size() x config().features floats into *out.
  // False with *error for a clip of another joint count or no frames.
  bool embed(const std::vector<Clip>& clips, std::vector<float>* out, std::string* error) const;

 private:
  struct Impl;
  explicit MotionEncoder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mofa

// A tiny corpus and model for the trainer's tests: smooth synthetic clips on
// the Bandai-like rig of tests/core/clip_fixtures.h (so mirroring and foot
// contacts work), split by split_of like the real corpus, and a model config
// small enough for hundreds of steps in seconds.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "../core/clip_fixtures.h"
#include "data/corpus.h"
#include "data/split.h"
#include "model/model_config.h"
#include "train/train_config.h"

namespace mofa::test {

// Each joint swings about its own axis, the root walks forward with a sway:
// a motion with structure to learn, different per seed. 30 fps like the corpus.
inline Clip smooth_clip(const Skeleton& s, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Clip c = still_clip(s, frames, 30.0f);
  const int J = s.num_joints();
  std::vector<Vec3> axes(J);
  std::vector<float> amp(J), phase(J);
  for (int j = 0; j < J; ++j) {
    axes[j] = glm::normalize(Vec3(u(rng), u(rng), u(rng)) + Vec3(0.0f, 0.0f, 1e-3f));
    amp[j] = 0.3f + 0.3f * u(rng);
    phase[j] = 3.0f * u(rng);
  }
  const float freq = 1.0f + 0.5f * u(rng), speed = 60.0f + 40.0f * u(rng);
  for (int f = 0; f < frames; ++f) {
    const float t = f / 30.0f;
    for (int j = 0; j < J; ++j) {
      c.frame_rotations(f)[j] =
          quat_from_axis_angle(axes[j], amp[j] * std::sin(6.2832f * freq * t + phase[j]));
    }
    c.root_positions[f] = Vec3(10.0f * std::sin(3.1416f * freq * t), 93.0f, speed * t);
  }
  return c;
}

// `clips` clips named so that split_of puts some in validation; frames vary
// (shorter than a window, as dataset 2's, and longer).
inline Corpus tiny_corpus(int clips, int min_frames = 40, int max_frames = 200) {
  Corpus corpus;
  corpus.root = "tiny";
  const Skeleton s = bandai_like_skeleton();
  for (int i = 0; i < clips; ++i) {
    ClipInfo info;
    info.path = "tiny/clip_" + std::to_string(i) + ".bvh";
    info.dataset = "tiny";
    corpus.infos.push_back(info);
    const int frames = min_frames + (i * 37) % (max_frames - min_frames + 1);
    corpus.clips.push_back(smooth_clip(s, frames, 100 + i));
  }
  return corpus;
}

inline ModelConfig tiny_model_config() {
  ModelConfig c;
  c.preset = "test";
  c.joints = 21;  // the Bandai-like rig
  c.max_frames = 120;
  c.d_model = 32;
  c.heads = 2;
  c.lmrs_blocks = 1;
  c.cim_layers = 1;
  c.tami_layers = 1;
  c.ffn_mult = 2;
  c.dropout = 0.1f;
  return c;
}

inline TrainConfig tiny_train_config() {
  TrainConfig c;
  c.batch = 8;
  c.frames = 60;
  c.lr_max = 1e-3;
  return c;
}

}  // namespace mofa::test

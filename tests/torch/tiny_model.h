// A tiny random-weight MoFA model with a 4-joint rig, for tests that need a
// model file but not a trained model (generate_test, sample_cli_test).
#pragma once

#include <torch/torch.h>

#include "clip/representation.h"
#include "model/trained_model.h"

namespace mofa::test {

// Hips with a leg pair (so the heading is defined) and a spine: C = 30.
inline Skeleton tiny_skeleton() {
  Skeleton s;
  auto add = [&](const char* name, int parent, Vec3 offset, Vec3 end) {
    s.names.push_back(name);
    s.parents.push_back(parent);
    s.offsets.push_back(offset);
    s.end_sites.push_back(end);
    s.has_end_site.push_back(parent >= 0 ? 1 : 0);  // the leaves, as BVH writes them
  };
  add("Hips", -1, Vec3(0, 90, 0), Vec3(0.0f));
  add("LeftUpLeg", 0, Vec3(9, -5, 0), Vec3(0, -80, 0));
  add("RightUpLeg", 0, Vec3(-9, -5, 0), Vec3(0, -80, 0));
  add("Spine", 0, Vec3(0, 12, 0), Vec3(0, 30, 0));
  return s;
}

inline ModelConfig tiny_config() {
  ModelConfig c;
  c.preset = "test";
  c.joints = 4;
  c.max_frames = 48;
  c.d_model = 16;
  c.heads = 2;
  c.lmrs_blocks = 1;
  c.cim_layers = 1;
  c.tami_layers = 1;
  c.ffn_mult = 2;
  c.dropout = 0.0f;
  return c;
}

// Statistics shaped like real ones: rotations ~N(0, 1), positions in cm.
inline FeatureStats tiny_stats(int joints) {
  FeatureStats st;
  const int local = local_feature_size(joints);
  for (int c = 0; c < local; ++c) st.mean.push_back(0.0f), st.std.push_back(0.5f);
  const float mean[] = {0, 90, 0, 0, 0, 0}, sd[] = {100, 10, 100, 0.7f, 0.7f, 1};
  for (int c = 0; c < kTrajectorySize; ++c) st.mean.push_back(mean[c]), st.std.push_back(sd[c]);
  return st;
}

inline TrainedModel tiny_model(uint64_t seed = 5) {
  TrainedModel m;
  m.config = tiny_config();
  torch::manual_seed(seed);
  m.model = MofaModel(m.config);
  m.stats = tiny_stats(m.config.joints);
  m.skeleton = tiny_skeleton();
  m.training = {{"steps", 0}};
  return m;
}

}  // namespace mofa::test

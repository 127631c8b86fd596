// Real corpus clips for the clip-op corpus tests: loads a few named BVH files
// from the corpus root ($MOFA_DATA_ROOT, else <source>/data/bandai-namco-motion)
// and skips, visibly, when they are not there.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "bvh/bvh.h"
#include "data/corpus.h"

namespace mofa::test {

inline std::string corpus_clip_path(const std::string& name) {
  // "dataset-2_walk_normal_001" -> <root>/Bandai-...-2/data/dataset-2_walk_normal_001.bvh
  const std::string set = name.rfind("dataset-1", 0) == 0 ? "1" : "2";
  return default_corpus_root() + "/Bandai-Namco-Research-Motiondataset-" + set + "/data/" + name + ".bvh";
}

// False when the file is absent (the caller skips); a load error fails the test.
inline bool load_corpus_clip(const std::string& name, Clip* out) {
  const std::string path = corpus_clip_path(name);
  if (!std::filesystem::exists(path)) return false;
  std::string error;
  EXPECT_TRUE(load_bvh_clip(path, out, &error)) << error;
  return out->num_frames > 0;
}

// Joint positions in double from float rotations, each normalised in
// double: measures what a transform does to the rotations, not float FK's
// own rounding at the corpus' distances (several metres, where a float step
// is 6e-5 cm) nor float quaternions' norm noise (1 +- 6e-8 per joint, which
// FK turns into a length error of ~1e-6 over an eight-joint chain).
// Bit-identical rotations give bit-identical positions here as in FK.
inline std::vector<glm::dvec3> joint_positions_double(const Clip& clip) {
  const int joints = clip.num_joints();
  std::vector<glm::dvec3> out(static_cast<size_t>(clip.num_frames) * joints);
  std::vector<glm::dquat> g(joints);
  for (int f = 0; f < clip.num_frames; ++f) {
    const Quat* q = clip.frame_rotations(f);
    glm::dvec3* p = out.data() + static_cast<size_t>(f) * joints;
    for (int j = 0; j < joints; ++j) {
      const glm::dquat local = glm::normalize(glm::dquat(q[j].w, q[j].x, q[j].y, q[j].z));
      const int parent = clip.skeleton.parents[j];
      if (parent < 0) {
        g[j] = local;
        p[j] = glm::dvec3(clip.root_positions[f]);
      } else {
        g[j] = g[parent] * local;
        p[j] = p[parent] + g[parent] * glm::dvec3(clip.skeleton.offsets[j]);
      }
    }
  }
  return out;
}

}  // namespace mofa::test

#define MOFA_REQUIRE_CORPUS_CLIP(name, clip)                           \
  Clip clip;                                                           \
  if (!mofa::test::load_corpus_clip(name, &clip))                      \
  GTEST_SKIP() << "corpus clip " << mofa::test::corpus_clip_path(name) \
               << " not found (set MOFA_DATA_ROOT or unpack the corpus into data/); skipping corpus test"

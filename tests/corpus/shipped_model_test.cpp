// The shipped model on clips it never trained on: `mofa sample --from-bvh`
// with no --model lands on the clip's keyframe poses and follows its path:
// exactly with the path imputed (the default), and with the path as a mere
// condition (--no-exact) well inside the metres a model ignoring it would
// stray on these walking and running clips. The bounds are floors, not
// figures tuned on these clips; the test prints the measured distances.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "bvh/bvh.h"
#include "clip/clip_ops.h"
#include "clip_corpus.h"
#include "data/split.h"
#include "io/resources.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

constexpr float kMaxExactPathErrorCm = 0.5f;
// One clip and one seed is a smoke test, not a measure: the 2026-12-18
// model strays 67 cm on the walk and 32 cm on the run here, while over 64
// validation clips its Traj.err with the path as a condition is 4.9 cm at
// K = 5 (docs/results.md section 9). A model that ignored the path would be
// metres off on these 4-5 m clips.
constexpr float kMaxConditionedPathErrorCm = 100.0f;

TEST(ShippedModel, FollowsTheHeldOutPathAndHitsTheKeys) {
  if (!fs::exists(shipped_model_path()))
    GTEST_SKIP() << "SKIPPED: no shipped model at " << shipped_model_path();
  const fs::path mofa = fs::read_symlink("/proc/self/exe").parent_path() / "mofa";
  const fs::path dir = fs::temp_directory_path() / ("mofa_shipped_" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const char* name : {"dataset-1_walk_angry_001", "dataset-2_run_active_009"}) {
    // Held out: the split's validation side.
    ASSERT_EQ(split_of(std::string("Bandai-Namco-Research-Motiondataset-") + (name[8] == '1' ? "1" : "2") +
                       "/data/" + name + ".bvh"),
              Split::kVal)
        << name;
    const std::string src = test::corpus_clip_path(name);
    if (!fs::exists(src)) GTEST_SKIP() << "SKIPPED: corpus clip " << src << " absent";
    for (const bool exact : {true, false}) {
      const std::string gen = (dir / "gen.bvh").string(), gt = (dir / "gt.bvh").string();
      const std::string cmd = "OMP_WAIT_POLICY=PASSIVE '" + mofa.string() + "' sample --from-bvh '" + src +
                              "' --keys 5 " + (exact ? "--path-fit 0 " : "--no-exact ") + "--out '" + gen +
                              "' > /dev/null && '" + mofa.string() + "' bvh convert '" + src + "' '" + gt +
                              "' --fps 20 --canonical > /dev/null";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      Clip g, t;
      std::string error;
      ASSERT_TRUE(load_bvh_clip(gen, &g, &error)) << error;
      ASSERT_TRUE(load_bvh_clip(gt, &t, &error)) << error;
      ASSERT_LE(g.num_frames, t.num_frames);
      double sum = 0.0;
      for (int f = 0; f < g.num_frames; ++f) {
        const Vec3 d = g.root_positions[f] - t.root_positions[f];
        sum += std::sqrt(d.x * d.x + d.z * d.z);
      }
      const double mean = sum / g.num_frames;
      std::printf("%s, %s: %d frames, mean root x/z distance to the given path %.2f cm\n", name,
                  exact ? "exact path and keys" : "path and keys as conditions", g.num_frames, mean);
      EXPECT_LT(mean, exact ? kMaxExactPathErrorCm : kMaxConditionedPathErrorCm) << name;
      if (!exact) continue;
      // Exact keyframes: both ends are keys (--keys 5), so their poses match.
      for (int f : {0, g.num_frames - 1})
        for (int j = 0; j < g.num_joints(); ++j)
          EXPECT_TRUE(same_rotation(g.frame_rotations(f)[j], t.frame_rotations(f)[j], 2e-3f))
              << name << " frame " << f << " " << g.skeleton.names[j];
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mofa

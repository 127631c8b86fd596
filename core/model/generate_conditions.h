// Internal to model/generate.cpp: a GenerateRequest turned into the model's
// condition inputs and the sampler's known values, as row-major host
// arrays, normalised by the model's feature statistics. No LibTorch, so it
// can be read (and tested) on its own.
#pragma once

#include <vector>

#include "clip/foot_lock.h"
#include "clip/window.h"
#include "model/generate_request.h"
#include "model/path_fit.h"

namespace mofa {

struct GenerateConditions {
  int frames = 0, joints = 0;
  std::vector<float> keys;       // T x 6J  normalised m1 rows at keyframes, 0 elsewhere
  std::vector<float> key_mask;   // T       1 at keyframes
  std::vector<float> key_joints; // T x J   1 on the joints a keyframe holds (every joint but for partial keys)
  bool any_partial = false;      // some keyframe holds only some joints
  std::vector<float> traj;       // T x 6   t where traj_mask is set (cm, cos/sin, rad/s), 0 elsewhere; raw, since
                                 //         each window moves it into its own frame before normalising
  std::vector<float> traj_mask;  // T x 6   1 where a trajectory channel is given (dh/dt where a frame and a
                                 // neighbour have headings)
  // Exact keyframes: the m1 rows at keyframes and the given trajectory
  // channels at keyframe frames. known is normalised (what the sampler
  // keeps), known_raw the same values before normalising (what the output
  // gets back, so denormalising adds no rounding there).
  std::vector<float> known, known_raw, known_mask;  // T x C each
  bool any_known = false;
  // exact_path with path_fit_seconds: the path's x, z and heading where it
  // runs over consecutive frames (a drawn path), followed by
  // fit_root_to_path rather than kept; lone waypoints and the path's rests
  // (model/path_rests.h) are still kept.
  PathTarget fit;
  // exact_path: where the body stands (model/stand.h stand_spans).
  std::vector<FrameSpan> stand;
};

// `request` must be valid (validate_generate_request) for `skeleton`; stats
// have motion_feature_size(J) channels. A keyframe's m1 row and its
// trajectory values are the representation's (motion_features of that one
// pose at its root): heading removed from the root block, cos/sin of its
// heading. Where a path point and a keyframe root share a frame the
// keyframe wins; a path point's heading fills cos and sin, its height y. A
// partial key gives (and, exact, keeps) only its joints' rows, no root.
GenerateConditions build_generate_conditions(const GenerateRequest& request, const Skeleton& skeleton,
                                             const FeatureStats& stats);

}  // namespace mofa

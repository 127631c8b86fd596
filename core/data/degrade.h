// degrade(): make a clip's root look video-captured, for the low-quality
// experiments. Monocular pose estimators get the body's pose roughly right
// but place it badly in the world, so only the root moves: its position
// (drift, jitter, a wrong overall scale, errors along the camera's line of
// sight) and its heading (jitter). Every other local rotation, the skeleton
// and the frame rate are copied unchanged.
//
// Deterministic: the same clip, parameters and seed give the same bits on
// every platform (own Gaussian sampler over std::mt19937_64, whose output
// the standard fixes; std::normal_distribution's is not fixed).
#pragma once

#include <cstdint>

#include "clip/clip.h"

namespace mofa {

struct DegradeParams {
  std::uint64_t seed = 1;
  // Per-frame white noise on root x, y, z (cm, standard deviation): the
  // frame-to-frame shake of per-frame estimates.
  float jitter_cm = 1.0f;
  // Per-frame white noise on the root's yaw (degrees, standard deviation).
  float heading_jitter_deg = 2.0f;
  // Random walk on ground x/z: after T seconds the error's standard deviation
  // is drift_cm_per_sqrt_s * sqrt(T) per axis (about 12 cm after 6 s).
  float drift_cm_per_sqrt_s = 5.0f;
  // Ground displacement from frame 0 scaled by N(1, scale_std): a monocular
  // camera cannot tell a small near walk from a large far one.
  float scale_std = 0.1f;
  // A camera looks along a random ground direction; along it the
  // displacement is stretched by a further N(1, depth_scale_std) and a slow
  // error of depth_error_cm (stationary standard deviation, correlation time
  // depth_time_s) is added: depth is what monocular video gets worst.
  float depth_scale_std = 0.15f;
  float depth_error_cm = 10.0f;
  float depth_time_s = 1.0f;
};

// A degraded copy of `clip`. All-zero parameters (other than the seed and
// depth_time_s) give back the clip unchanged.
Clip degrade(const Clip& clip, const DegradeParams& params);

}  // namespace mofa

// What the editor (or `mofa sample`) asks the model for: an immutable value
// with keyframe poses, a root path and the sampler settings. No LibTorch
// here; the generator that answers it is model/generate.h.
//
// Frames are at the model's rate (20 fps, clip/window.h), 0-based. Positions
// are cm in the request's world frame, which is the frame the model was
// trained in: frame 0 near the x/z origin, facing +Z, the ground at y = 0
// (docs/representation.md, "Canonicalisation"). The output is not moved or
// turned afterwards, so its trajectory is in that same frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa {

// A pose the motion must pass through.
struct Keyframe {
  int frame = 0;
  // J local rotations, as Clip stores them (the root's is its world
  // rotation, heading included). Any non-zero length; normalised here.
  std::vector<Quat> local_rotations;
  // When set, the root's position and heading (from local_rotations[0], as
  // heading.h defines it) constrain the trajectory at this frame; when not,
  // only the pose below the heading does (the character may stand anywhere,
  // facing anywhere).
  bool has_root = true;
  Vec3 root_position{0.0f};
  // A partial key: the joints whose rotations it holds (sorted, distinct),
  // every other joint and the root left to the model; has_root is then
  // ignored. Empty: every joint. Needs a model trained with partial keys
  // (ModelConfig::key_joints).
  std::vector<int> joints;
};

// A point of the root's path on the ground: a drawn path gives x/z on many
// frames, waypoints on a few. Height and heading only when given.
struct PathPoint {
  int frame = 0;
  float x = 0.0f, z = 0.0f;  // cm
  bool has_height = false;
  float y = 0.0f;  // root height, cm above the ground
  bool has_heading = false;
  float heading = 0.0f;  // radians, 0 faces +Z (heading.h)
};

bool operator==(const Keyframe& a, const Keyframe& b);
bool operator==(const PathPoint& a, const PathPoint& b);

constexpr int kMaxCandidates = 16;
// The samplers a request may name (diffusion/sampler.h's make_sampler makes
// each): DPM-Solver++ 2M, DDIM, DDPM. The one list the editor, projects and
// requests check against.
constexpr const char* kSamplerNames[] = {"dpmpp", "ddim", "ddpm"};
constexpr int kSamplers = 3;
bool known_sampler(const std::string& name);
// 2 minutes at 20 fps. A request longer than the model's window is sampled
// as overlapping windows denoised together (model/long_denoiser.h).
constexpr int kMaxRequestFrames = 2400;
constexpr int kMaxSamplerSteps = 1000;
constexpr float kMaxPathGuidance = 5.0f;
constexpr float kMaxPathFitSeconds = 5.0f;
// Path points (x, z, and y where given) stay within 10 km of the origin:
// 2 minutes at a sprint is 1.2 km.
constexpr float kMaxPathCoordinateCm = 1e6f;

struct GenerateRequest {
  int frames = 120;
  std::vector<Keyframe> keyframes;  // at most one per frame
  std::vector<PathPoint> path;      // at most one per frame; a keyframe's root wins where both are given
  // Imputation during sampling (diffusion/sampler.h): the generated pose at
  // each keyframe is the given one (to float rounding) and the given
  // trajectory channels at keyframe frames are kept, while the frames
  // around them are denoised against them at every step, so they do not pop.
  bool exact_keyframes = true;
  // Imputation of the path: on every path frame the given trajectory
  // channels (x, z, and height and heading where given) are kept, so the
  // root follows the drawn path exactly; false makes the path a condition
  // the model may stray from (it did by 25-35 cm on held-out clips).
  bool exact_path = true;
  // With exact_path: > 0 follows a path over consecutive frames (a drawn
  // one; waypoints stay exact) at time scales above this many seconds
  // (model/path_fit.h) instead of imputing its x, z and heading on every
  // frame, so the model's own sway and speed pulse stay and its
  // planted feet creep less; the root then strays from the path by that
  // sway, a few cm. 0: every given value exact (heights and keys' roots
  // always are). 0.5 s by `mofa eval --drawn-path` on the validation walks
  // (docs/results.md D); `mofa eval --exact-path` keeps 0, its protocol.
  float path_fit_seconds = 0.5f;
  // After sampling, the gap between each imputed value and where the
  // model's motion on either side was heading is spread over the free frames
  // within this many seconds of it (a cosine falloff that is gone by the next
  // imputed value), so the motion arrives at a key, a path or a kept range
  // without a jolt; the imputed values stay exact. 0: no blending. 2 s by
  // `mofa eval --exact-path` on the validation side (docs/results.md
  // section 8; 0.5, 0.8, 1.2 and 2 s tried, each better than the last).
  float blend_seconds = 2.0f;
  // Classifier-free guidance on the path and the keys' roots: each step's x0
  // is u + w (c - u), c predicted with them and u without (training drops
  // them 15% of the time, train_config's traj_mask.none), so w > 1 pushes
  // the motion towards the path it was given. 1: one prediction, no push.
  float path_guidance = 1.0f;
  std::string sampler = "dpmpp";  // "dpmpp" (DPM-Solver++ 2M), "ddim" or "ddpm"
  int steps = 35;                 // [1, kMaxSamplerSteps]
  uint64_t seed = 1;              // same request + seed -> bitwise the same clips
  int candidates = 1;             // [1, kMaxCandidates]; each its own noise
};

// Checks a request against a model: frames in [1, max_frames], keyframe and
// path frames in range and at most one of each per frame, J rotations per
// keyframe, finite non-zero values, path points within
// kMaxPathCoordinateCm, steps, candidates and the sampler name. False with
// *error naming the offending field ("keyframes[2].frame: ...").
bool validate_generate_request(const GenerateRequest& request, const Skeleton& skeleton, int max_frames,
                               std::string* error);

// Empty when the point's x, z (and y where given) are within
// kMaxPathCoordinateCm; else the first that is not, as "x: 1e+09 cm is more
// than 10 km from the origin". The editor's documents keep the same rule.
std::string path_point_too_far(const PathPoint& p);

// `count` frames of [0, frames) spread evenly with both ends included
// (round(i (frames - 1) / (count - 1))); a single one is the middle frame
// ((frames - 1) / 2), none for 0. count must be <= frames.
std::vector<int> evenly_spread_frames(int frames, int count);

// The frames of `keys`, in their order (what Lock feet pins).
std::vector<int> key_frames(const std::vector<Keyframe>& keys);

// Frame `frame` of `clip` as a keyframe with its root.
Keyframe keyframe_from_clip(const Clip& clip, int frame);

// A request that re-creates `clip` (at the model's rate, in the model's
// frame: window_clip gives both): its root position and heading as a path on
// every frame, and `keys` evenly spread keyframe poses with their roots.
// Sampler settings keep their defaults.
GenerateRequest request_from_clip(const Clip& clip, int keys);

}  // namespace mofa

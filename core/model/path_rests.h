// Where a request's root stands still, and Lock feet for a generated
// request: planted through those stretches. The model keeps shifting its
// feet where the path stops (docs/results.md D: 0-0.7 still frames in the
// last second of every drawn case), so a foot that has come down while the
// path holds stays down until it moves on.
#pragma once

#include <string>
#include <vector>

#include "clip/foot_lock.h"
#include "model/generate_request.h"

namespace mofa {

// A stop: at least kRestFrames consecutive path frames within kRestCm of the
// stop's first point (a drawn hold, stand_at_end, a captured root at rest).
constexpr int kRestFrames = 10;
constexpr float kRestCm = 1.0f;
std::vector<FrameSpan> path_rests(const std::vector<PathPoint>& path);

// lock_generated_feet (clip/foot_lock.h) for a clip generated for keys and
// path: the keys' frames pinned, the feet held through the path's rests and,
// with exact_path, stepping to where the body stands (model/stand.h).
bool lock_request_feet(const Clip& clip, const std::vector<float>& contact_prob,
                       const std::vector<Keyframe>& keys, const std::vector<PathPoint>& path, bool exact_path,
                       Clip* out, std::string* error);

}  // namespace mofa

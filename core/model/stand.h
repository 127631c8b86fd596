// Standing where the path stands. No walk in the corpus comes to rest or
// starts from it (0 of 606 walks faster than 0.5 m/s; docs/results.md D),
// so at a held end the model walks on the spot while the path holds the
// root: its stance foot slides 3-6 cm a frame. In each stretch where the
// body stands, every x0 the sampler sees gets its lower body (the pelvis'
// tilt, root height, place and heading, and the legs) held at its own mean
// over that stretch, so both feet stand still; the frames before it are the
// model's, denoised against it, and the blend after sampling brings them
// in. The arms, spine and head stay free. No LibTorch.
#pragma once

#include <vector>

#include "clip/foot_lock.h"
#include "model/generate_request.h"
#include "skeleton/skeleton.h"

namespace mofa {

// How long after the path stops the body stands, and how long before it
// moves again it is let go (the model then sets off on its own).
constexpr int kSettleFrames = 15;
constexpr int kSetOffFrames = 10;
// A rest is a stop (or a start) when the path within kSettleFrames of it is
// this far from it: a walk's is 75 cm at 1 m/s, a standing gesture's root
// sways a few cm and its legs are the model's to move (a kick, a bow).
constexpr float kStandTravelCm = 20.0f;

// The stretches where the body stands: each rest of the path
// (model/path_rests.h) that the path walks into or out of, from
// kSettleFrames after it begins (from its first frame where the path starts
// there) to kSetOffFrames before the path moves on (to its last frame where
// nothing follows), less kSettleFrames either side of each frame in
// `leg_keys` (keys that pose a leg: the key's motion is the model's to make).
std::vector<FrameSpan> stand_spans(const std::vector<PathPoint>& path, const std::vector<int>& leg_keys = {});

// The frames of the keys that pose a leg (a whole key, or a partial key
// holding one of body_groups.h's leg joints): stand_spans' leg_keys.
std::vector<int> leg_key_frames(const std::vector<Keyframe>& keys, const Skeleton& skeleton);

// The feature channels held (sorted): the root's block, the legs' joints
// (body_groups.h) and the trajectory but its heading rate, which is 0.
// rate_channel gets the heading rate's.
std::vector<int> stand_channels(const Skeleton& skeleton, int* rate_channel);

// rows: frames x C raw feature rows. On every frame of each span the
// channels get their mean over the span (cos and sin of the heading
// together, renormalised), or where `known_mask` (frames x C, may be null)
// gives a channel on some of the span's frames, the mean of those values;
// the heading rate becomes 0.
void hold_stand(float* rows, int frames, int channels, const std::vector<FrameSpan>& spans,
                const std::vector<int>& held, int rate_channel, const float* known_raw, const float* known_mask);

}  // namespace mofa

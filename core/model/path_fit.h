// Following a drawn path without erasing the gait: the root's slow part is
// moved onto the path while the model's own sway and speed pulse (a captured
// pelvis moves 5-9 cm a frame around a 7 cm pace) stay on top of it. Exact
// imputation sets the root to the path on every frame, so it glides at the
// path's even pace and the stance foot, which the model's rotations plant
// for a pulsing pelvis, creeps 1-2 cm a frame. No LibTorch.
#pragma once

#include <vector>

namespace mofa {

// Per frame, what the path asks of the root: x, z (cm) and heading
// (radians), each with a mask (1 = given).
struct PathTarget {
  int frames = 0;
  std::vector<float> value;  // frames x 3: x, z, heading
  std::vector<float> mask;   // frames x 3
  bool any() const;
};

// rows: frames x C raw feature rows (representation.h) with the trajectory
// at `offset`. Moves the root by the Gaussian low-pass (sigma `sigma_frames`)
// of its gap to the target, a normalised convolution over the frames that
// have one (so a frame between two given ones takes their blend, and one
// far from any is left alone): root = path + the high-pass of the model's
// deviation from it. The heading turns by the low-passed gap angle (cos and
// sin rotated together). Frames and channels without a target nearby are
// moved by less, fading as the Gaussian does. corridor_cm > 0: then a frame
// with an x, z target is drawn to within corridor_cm of it (softly: the
// distance d becomes corridor * tanh(d / corridor): at 10 cm a 3 cm sway
// keeps 97% of itself, 5 cm 92%): a corner the model cuts faster than the low-pass follows.
void fit_root_to_path(float* rows, int frames, int channels, int offset, const PathTarget& target,
                      float sigma_frames, float corridor_cm = 0.0f);

// The generator's corridor: a 2 m/s hairpin dragged in the editor missed its
// point by 52 cm with the fit alone, 11.5 cm with this; on the validation
// side's drawn paths path error -20 to -25%, JS -4 to -6%, stance the same
// to 0.4 points (docs/results.md D, "corridor"). 20 cm left the zig-zag and
// the tight circle 8-10 cm off the path.
constexpr float kPathCorridorCm = 10.0f;

}  // namespace mofa

// How a request longer than the model's window is cut: overlapping windows
// of the model's length, denoised together (model/long_denoiser.h). No
// LibTorch, so it can be tested on its own.
#pragma once

#include <vector>

namespace mofa {

// Two thirds of a window: 80 of 120 frames, so a frame inside an overlap
// is seen by two windows with 40 frames of context on its far side.
constexpr int window_stride(int window) { return window * 2 / 3 > 0 ? window * 2 / 3 : 1; }

// The first frames of the windows that cover [0, frames): 0, stride, ...,
// and the last window ends at `frames` exactly (it may overlap its
// neighbour by more than the others). One window at 0 when frames <= window.
std::vector<int> window_starts(int frames, int window, int stride);

// Where windows meet: every window's first and last frame that lies inside
// the clip (not 0 or frames - 1), sorted, once each. Empty for one window.
std::vector<int> window_seams(int frames, int window, int stride);

// A window's weight on its frame i of `window` frames where windows
// overlap: a triangle that falls off toward both edges and never reaches 0,
// so a frame only one window sees keeps its prediction as it is.
float window_weight(int i, int window);

}  // namespace mofa

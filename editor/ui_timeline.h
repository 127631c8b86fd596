// The timeline's own state (ui_timeline.cpp draws it): its view of the
// frames, the playback range, the drags on its ruler and lanes.
#pragma once

namespace mofa {

struct TimelineState {
  float view_first = 0.0f, view_span = 0.0f;  // shows frames [first, first + span]; span 0: all
  int play_first = 0, play_last = -1;         // the playback range; -1: to the last frame
  bool loop = true;
  int dragged_dot = -1;   // frame of the path point being retimed, -1 none
  int dragged_key = -1;   // frame of the key being dragged, -1 none
  int range_anchor = -1;  // where a shift+drag on the ruler began
  int plot = 0;  // the per-frame curve: 0 off, 1 foot slide, 2 path deviation, 3 acceleration, 4 stance
  int key_group = -1;  // what K keys: -1 the whole pose, else a BodyGroup (a partial key)
};

// The playback range as typed into the start and end fields, `last` the
// clip's last frame: an end before the start (or a start after the end)
// swaps them rather than collapsing the range; true when it swapped.
bool set_playback_range(TimelineState* t, int start, int end, int last);

}  // namespace mofa

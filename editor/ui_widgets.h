// Widgets the panels share.
#pragma once

namespace mofa {

// A DragInt whose value reaches the caller only when the edit ends (Enter,
// focus loss, mouse release): typing 42 must not apply 4 first, and
// dragging the clip shorter must not drop keys and path points on the way.
bool drag_int_on_commit(const char* label, int* value, float speed, int lo, int hi);

}  // namespace mofa

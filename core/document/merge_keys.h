// Undo merge keys (Document::apply): edits with the same key while a
// gesture is open become one undo step. The kind sits in the top byte, so
// keys of different tools never collide whatever their index.
#pragma once

#include <cstdint>

namespace mofa {

enum class MergeKind : uint64_t {
  kSettingsField = 1,  // + field index: one step per field drag
  kPathField,          // + field index
  kJointField,         // + joint: the inspector's Euler fields
  kTimelineDrag,       // + the UI frame count when the drag began: a key or point moved on the timeline
  kPathDrag,           // + the UI frame count when the drag began: a path point dragged or sketched
  kRingDrag,           // + the UI frame count when the drag began: a rotate ring turned
};

constexpr uint64_t merge_key(MergeKind kind, uint64_t index) {
  return static_cast<uint64_t>(kind) << 56 | (index & ((uint64_t{1} << 56) - 1));
}

}  // namespace mofa

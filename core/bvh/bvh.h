// BVH in and out. Parsing (text -> BvhDocument) is separate from building
// (BvhDocument -> Clip), as ozz separates Raw* from runtime types: the parser
// deals with text, the builder with invariants.
//
// Every error message is "FILE:LINE: message" (LINE 0 when not about a line).
#pragma once

#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa {

enum class BvhChannel : unsigned char { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into BvhDocument::joints, depth-first
  Vec3 offset{0.0f};
  std::vector<BvhChannel> channels;  // 0, 3 or 6 of them, any order
  int first_channel = 0;             // column of channels[0] in a frame row
  bool has_end_site = false;
  Vec3 end_site{0.0f};
};

struct BvhDocument {
  std::vector<BvhJoint> joints;
  int num_channels = 0;
  int num_frames = 0;
  double frame_time = 0.0;
  std::vector<float> values;  // num_frames * num_channels, as in the file
};

// Parses BVH text. `filename` only labels errors. False with *error set on
// malformed input; never throws, never reads past `text`.
bool parse_bvh(const std::string& text, const std::string& filename, BvhDocument* out, std::string* error);
bool read_bvh_file(const std::string& path, BvhDocument* out, std::string* error);

// Bump whenever clip_from_bvh's output for the same file changes: caches of
// built clips (the corpus cache) include it in their version.
constexpr unsigned kBvhBuilderVersion = 2;

struct BvhBuildOptions {
  // Drop a root joint that never rotates and has exactly one child and no End
  // Site (Bandai-Namco's `joint_Root`), so the moving child becomes the root;
  // the dropped root's translation is added to the child's.
  bool collapse_static_root = true;
};
bool clip_from_bvh(const BvhDocument& doc, const std::string& filename, Clip* out, std::string* error,
                   const BvhBuildOptions& options = {});

// Read + build in one step: what most callers want.
bool load_bvh_clip(const std::string& path, Clip* out, std::string* error, const BvhBuildOptions& options = {});

// Root gets 6 channels (position then rotation), other joints 3 rotation
// channels, all in `order`. Values printed with enough digits to round-trip.
std::string bvh_text(const Clip& clip, const EulerOrder& order = EulerOrder{});
bool write_bvh_file(const std::string& path, const Clip& clip, std::string* error,
                    const EulerOrder& order = EulerOrder{});

}  // namespace mofa

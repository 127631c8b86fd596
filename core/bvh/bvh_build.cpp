// BvhDocument -> Clip: the builder that owns the invariants the text parser
// does not (channel layout, parent order) and the BVH conventions we follow:
//
// - A position channel gives the joint's local translation and replaces its
//   OFFSET (Blender's reading). The root's per-frame translation comes from
//   its position channels, or from its OFFSET when it has none.
// - A non-root joint's skeleton has one fixed offset, so a non-root joint with
//   position channels takes frame 0's values (Bandai-Namco writes 6 channels
//   on every joint, with constant positions equal to the offsets).
// - Rotation channels are Euler angles in degrees, composed in the joint's
//   own channel order (quat_from_euler).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bvh/bvh.h"

namespace mofa {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Where a joint's values sit in a frame row.
struct Columns {
  int position[3] = {-1, -1, -1};  // column per axis, -1 when absent
  int rotation[3] = {-1, -1, -1};  // columns in channel order
  EulerOrder order;
  bool has_position = false;
  bool has_rotation = false;
};

// Checks one joint's channel list (a document may be built by hand, not only
// by parse_bvh) and maps it to columns.
bool decode_channels(const BvhJoint& j, int num_channels, Columns* c, std::string* why) {
  const int n = static_cast<int>(j.channels.size());
  if (n != 0 && n != 3 && n != 6) {
    *why = "joint '" + j.name + "' has " + std::to_string(n) + " channels; expected 0, 3 or 6";
    return false;
  }
  if (j.first_channel < 0 || j.first_channel + n > num_channels) {
    *why = "joint '" + j.name + "' has channels outside the frame row";
    return false;
  }
  int positions = 0, rotations = 0;
  for (int i = 0; i < n; ++i) {
    const int kind = static_cast<int>(j.channels[i]);
    const int column = j.first_channel + i;
    if (kind < 3) {
      if (c->position[kind] >= 0) {
        *why = "joint '" + j.name + "' repeats a position channel";
        return false;
      }
      c->position[kind] = column;
      ++positions;
    } else {
      const int axis = kind - 3;
      for (int r = 0; r < rotations; ++r) {
        if (c->order.axes[r] == axis) {
          *why = "joint '" + j.name + "' repeats a rotation channel";
          return false;
        }
      }
      c->order.axes[rotations] = axis;
      c->rotation[rotations] = column;
      ++rotations;
    }
  }
  if ((positions != 0 && positions != 3) || (rotations != 0 && rotations != 3)) {
    *why = "joint '" + j.name + "' needs 3 position and/or 3 rotation channels";
    return false;
  }
  c->has_position = positions == 3;
  c->has_rotation = rotations == 3;
  return true;
}

Vec3 position_at(const float* row, const Columns& c) {
  return Vec3(row[c.position[0]], row[c.position[1]], row[c.position[2]]);
}

// The root to drop: it never rotates, has exactly one child, which has
// position channels of its own (the real root, as Bandai-Namco's Hips under
// `joint_Root`), and no End Site of its own. It may translate (4
// Bandai-Namco clips move `joint_Root`); with no rotation its translation
// simply adds to the child's. A child without position channels keeps its
// root: a clip we wrote whose hips happen not to turn reads back whole.
bool is_translation_only_root(const BvhDocument& doc, const std::vector<Columns>& columns) {
  const int num_joints = static_cast<int>(doc.joints.size());
  if (num_joints < 2 || doc.joints[0].has_end_site) return false;
  int children = 0, child = 0;
  for (int j = 1; j < num_joints; ++j)
    if (doc.joints[j].parent == 0) ++children, child = j;
  if (children != 1 || !columns[child].has_position) return false;
  const Columns& root_columns = columns[0];
  if (!root_columns.has_rotation) return true;
  for (int f = 0; f < doc.num_frames; ++f) {
    const float* row = doc.values.data() + static_cast<size_t>(f) * doc.num_channels;
    for (int axis : root_columns.rotation) {
      if (row[axis] != 0.0f) return false;
    }
  }
  return true;
}

}  // namespace

bool clip_from_bvh(const BvhDocument& doc, const std::string& filename, Clip* out, std::string* error,
                   const BvhBuildOptions& options) {
  auto fail = [&](const std::string& message) {
    if (error) *error = filename + ":0: " + message;
    return false;
  };
  const int num_joints = static_cast<int>(doc.joints.size());
  if (num_joints == 0) return fail("no joints");
  if (doc.num_frames < 0 || doc.num_channels < 0 ||
      doc.values.size() != static_cast<size_t>(doc.num_frames) * static_cast<size_t>(doc.num_channels))
    return fail("frame values do not match Frames x channels");
  if (!(doc.frame_time > 0.0) || !std::isfinite(1.0 / doc.frame_time)) return fail("Frame Time must be > 0");

  std::vector<Columns> columns(num_joints);
  std::string why;
  for (int j = 0; j < num_joints; ++j) {
    const int parent = doc.joints[j].parent;
    if ((j == 0) != (parent < 0) || parent >= j)
      return fail("joint '" + doc.joints[j].name + "' breaks the depth-first parent order");
    if (!decode_channels(doc.joints[j], doc.num_channels, &columns[j], &why)) return fail(why);
  }

  // Dropping the translation-only root adds its translation to the new
  // root's; its rotation is the identity, so nothing else changes.
  const int first = options.collapse_static_root && is_translation_only_root(doc, columns) ? 1 : 0;
  auto base = [&](const float* row) {
    if (first == 0) return Vec3(0.0f);
    return columns[0].has_position ? position_at(row, columns[0]) : doc.joints[0].offset;
  };
  const Vec3 base0 = doc.num_frames > 0 ? base(doc.values.data()) : first ? doc.joints[0].offset : Vec3(0.0f);

  Clip clip;
  const int kept = num_joints - first;
  Skeleton& s = clip.skeleton;
  s.names.resize(kept);
  s.parents.resize(kept);
  s.offsets.resize(kept);
  s.end_sites.resize(kept);
  s.has_end_site.resize(kept);
  for (int k = 0; k < kept; ++k) {
    const BvhJoint& j = doc.joints[k + first];
    s.names[k] = j.name;
    s.parents[k] = k == 0 ? -1 : j.parent - first;
    if (k == 0) {
      s.offsets[k] = base0 + j.offset;
    } else if (columns[k + first].has_position && doc.num_frames > 0) {
      s.offsets[k] = position_at(doc.values.data(), columns[k + first]);
    } else {
      s.offsets[k] = j.offset;
    }
    s.end_sites[k] = j.end_site;
    s.has_end_site[k] = j.has_end_site ? 1 : 0;
  }

  // BVH writes 1/30 s as 0.0333333: snap rates that round-trip that way to
  // the integer they stand for, so "30 fps" clips really are 30 fps.
  const double fps = 1.0 / doc.frame_time, whole = std::round(fps);
  clip.fps = static_cast<float>(whole >= 1.0 && std::fabs(fps - whole) < 1e-5 * whole ? whole : fps);
  clip.num_frames = doc.num_frames;
  clip.rotations.resize(static_cast<size_t>(doc.num_frames) * kept);
  clip.root_positions.resize(doc.num_frames);
  const Columns& root = columns[first];
  for (int f = 0; f < doc.num_frames; ++f) {
    const float* row = doc.values.data() + static_cast<size_t>(f) * doc.num_channels;
    clip.root_positions[f] = base(row) + (root.has_position ? position_at(row, root) : doc.joints[first].offset);
    Quat* q = clip.frame_rotations(f);
    for (int k = 0; k < kept; ++k) {
      const Columns& c = columns[k + first];
      if (!c.has_rotation) {
        q[k] = Quat(1.0f, 0.0f, 0.0f, 0.0f);
        continue;
      }
      const Vec3 angles(static_cast<float>(row[c.rotation[0]] * kDegToRad),
                        static_cast<float>(row[c.rotation[1]] * kDegToRad),
                        static_cast<float>(row[c.rotation[2]] * kDegToRad));
      q[k] = quat_from_euler(angles, c.order);
    }
  }
  if (!clip.valid(&why)) return fail(why);
  *out = std::move(clip);
  return true;
}

bool load_bvh_clip(const std::string& path, Clip* out, std::string* error, const BvhBuildOptions& options) {
  BvhDocument doc;
  if (!read_bvh_file(path, &doc, error)) return false;
  return clip_from_bvh(doc, path, out, error, options);
}

}  // namespace mofa

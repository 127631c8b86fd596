#include "document/shown_pose.h"

#include <cmath>

#include "clip/clip_ops.h"
#include "document/edits.h"

namespace mofa {

const Skeleton& shown_skeleton(const DocumentData& d) {
  const Clip* c = d.display_clip();
  return c && c->num_frames > 0 ? c->skeleton : *d.rig;
}

const Keyframe* posed_key(const DocumentData& d, float frame, bool playing) {
  if (playing || shown_skeleton(d).num_joints() != d.rig->num_joints()) return nullptr;
  return d.key_at(static_cast<int>(std::lround(frame)));
}

Vec3 standing_at(const Clip& rest, const std::vector<PathPoint>& path, int frame) {
  Vec3 at(0.0f);
  std::vector<Quat> pose(rest.num_joints());
  sample_pose(rest, 0.0, pose.data(), &at);
  at.x = at.z = 0.0f;
  for (const PathPoint& p : path)
    if (p.frame == frame) at.x = p.x, at.z = p.z;
  return at;
}

ShownPose shown_pose(const DocumentData& d, const Clip& rest, float frame, bool playing) {
  ShownPose s;
  std::vector<Quat>& rotations = s.local;
  if (const Clip* c = d.display_clip(); c && c->num_frames > 0) {
    rotations.assign(c->num_joints(), Quat(1, 0, 0, 0));
    sample_pose(*c, frame / d.settings.fps * c->fps, rotations.data(), &s.root);
  } else if (!d.keys.empty()) {
    // Between keys: SLERP, as the interpolation baseline; held outside.
    rotations.assign(d.rig->num_joints(), Quat(1, 0, 0, 0));
    const Keyframe* a = &d.keys.front();
    const Keyframe* b = a;
    for (const Keyframe& k : d.keys) {
      if (k.frame <= frame) a = &k;
      if (k.frame >= frame) {
        b = &k;
        break;
      }
      b = &k;
    }
    const float t = b->frame > a->frame ? (frame - a->frame) / (b->frame - a->frame) : 0.0f;
    for (int j = 0; j < d.rig->num_joints(); ++j)
      rotations[j] = slerp(a->local_rotations[j], b->local_rotations[j], t);
    const Vec3 standing = standing_at(rest, model_path(d), static_cast<int>(std::lround(frame)));
    s.root = (a->has_root ? a->root_position : standing) * (1.0f - t) +
             (b->has_root ? b->root_position : standing) * t;
  } else {
    rotations.assign(d.rig->num_joints(), Quat(1, 0, 0, 0));
    sample_pose(rest, 0.0, rotations.data(), &s.root);
  }
  // A generated clip passes through its keys, so this changes nothing on
  // screen until a key is edited; a key without a root stands on the clip's.
  if (const Keyframe* k = posed_key(d, frame, playing)) {
    rotations = k->local_rotations;
    if (k->has_root) s.root = k->root_position;
  }
  const Skeleton& sk = shown_skeleton(d);
  s.positions.resize(sk.num_joints());
  s.global.resize(sk.num_joints());
  forward_kinematics(sk, s.local.data(), s.root, s.positions.data(), s.global.data());
  return s;
}

}  // namespace mofa

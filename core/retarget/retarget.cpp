#include "retarget/retarget.h"

#include <algorithm>
#include <cmath>

namespace mofa {
namespace {

bool is_descendant(const Skeleton& sk, int j, int ancestor) {
  for (int k = sk.parents[j]; k >= 0; k = sk.parents[k])
    if (k == ancestor) return true;
  return false;
}

int hops_below(const Skeleton& sk, int j, int ancestor) {
  int n = 0;
  for (int k = j; k != ancestor; k = sk.parents[k]) ++n;
  return n;
}

// The joint of body part b, -1 when none.
int joint_of(const std::vector<BodyPart>& parts, BodyPart b) {
  const auto it = std::find(parts.begin(), parts.end(), b);
  return it == parts.end() ? -1 : static_cast<int>(it - parts.begin());
}

int hips_of(const Skeleton& sk) { return std::max(0, joint_of(body_parts(sk, nullptr), BodyPart::kHips)); }

// Hips above the lowest joint, cm, in the pose `p`.
float hips_height(const Skeleton& sk, const std::vector<Vec3>& p) {
  float lowest = p[0].y;
  for (const Vec3& q : p) lowest = std::min(lowest, q.y);
  return p[hips_of(sk)].y - lowest;
}

// A body region's axes (left, up, forward: the columns) in each rig's rest
// pose, from target joints the map pairs with source joints: up from `base`
// to `top`, left from `right` to `left`. The hips' region (legs and spine)
// and the chest's (arms, neck, head) each have their own, for a rest pose
// need not stand straight (ours holds the chest a quarter turn from the
// hips). ok false where a joint is missing or the axes degenerate.
struct Region {
  Mat3 target, source;
  bool ok = false;
};

bool region_axes(Vec3 up, Vec3 left, Mat3* out) {
  if (glm::length(up) < 1e-4f) return false;
  up = glm::normalize(up);
  left -= glm::dot(left, up) * up;
  if (glm::length(left) < 1e-4f) return false;
  left = glm::normalize(left);
  *out = Mat3(left, up, glm::cross(left, up));
  return true;
}

Region region_of(const std::vector<Vec3>& rest_t, const std::vector<Vec3>& rest_s, const JointMap& map, int base,
                 int top, int left, int right) {
  Region r;
  for (int j : {base, top, left, right})
    if (j < 0 || map.source_of[j] < 0) return r;
  const auto& s = map.source_of;
  r.ok = region_axes(rest_t[top] - rest_t[base], rest_t[left] - rest_t[right], &r.target) &&
         region_axes(rest_s[s[top]] - rest_s[s[base]], rest_s[s[left]] - rest_s[s[right]], &r.source);
  return r;
}

// The rest-pose turn laying the target's bone direction `dt` along the
// source's `ds`; with a region, also the bone's twist, so that the region
// axis most across the bone in both rigs maps onto its counterpart (the
// shortest arc alone turns the chest a quarter turn about the spine when
// the rest poses hold it differently: the mesh twists open at the waist).
Quat lay_bone(Vec3 dt, Vec3 ds, const Region* region) {
  dt = glm::normalize(dt), ds = glm::normalize(ds);
  if (!region || !region->ok) return shortest_arc(dt, ds);
  int best = -1;
  float across = 0.3f;  // at least 17 degrees off the bone in both rigs
  for (int k = 0; k < 3; ++k) {
    const float a = std::min(glm::length(glm::cross(region->target[k], dt)), glm::length(glm::cross(region->source[k], ds)));
    if (a > across) best = k, across = a;
  }
  if (best < 0) return shortest_arc(dt, ds);
  auto frame = [](const Vec3& d, Vec3 r) {
    r = glm::normalize(r - glm::dot(r, d) * d);
    return Mat3(d, r, glm::cross(d, r));
  };
  return glm::normalize(quat_from_mat3(frame(ds, region->source[best]) * glm::transpose(frame(dt, region->target[best]))));
}

}  // namespace

float leg_length(const Skeleton& sk) {
  const std::vector<BodyPart> parts = body_parts(sk, nullptr);
  const std::vector<Vec3> p = rest_positions(sk);
  float sum = 0.0f;
  int sides = 0;
  const BodyPart legs[2][3] = {{BodyPart::kUpperLegL, BodyPart::kLowerLegL, BodyPart::kFootL},
                               {BodyPart::kUpperLegR, BodyPart::kLowerLegR, BodyPart::kFootR}};
  for (const auto& leg : legs) {
    const int a = joint_of(parts, leg[0]), b = joint_of(parts, leg[1]), c = joint_of(parts, leg[2]);
    if (a < 0 || b < 0 || c < 0) continue;
    sum += glm::length(p[b] - p[a]) + glm::length(p[c] - p[b]);
    ++sides;
  }
  return sides > 0 ? sum / sides : 0.0f;
}

bool retarget_clip(const Clip& source, const Skeleton& target, const JointMap& map, Clip* out,
                   std::string* error, RootPath root, const Quat* source_standing) {
  const int ns = source.num_joints(), nt = target.num_joints();
  if (static_cast<int>(map.source_of.size()) != nt) {
    *error = "joint map: " + std::to_string(map.source_of.size()) + " entries for a target of " +
             std::to_string(nt) + " joints";
    return false;
  }
  for (int s : map.source_of) {
    if (s >= ns) return *error = "joint map: source joint " + std::to_string(s) + " out of range", false;
  }
  // Per mapped target joint: the rest-pose turn that lays its bone (toward
  // its nearest mapped descendant) along the source's corresponding bone in
  // the source's reference pose (rest_s: standing, else its rest pose),
  // twisted as its body region says; `unstand` undoes the reference pose's
  // global rotation of each source joint, so a frame turns the target by
  // the source's turn from that pose.
  const std::vector<Vec3> rest_t = rest_positions(target);
  std::vector<Vec3> rest_s = rest_positions(source.skeleton);
  std::vector<Quat> unstand(ns, Quat(1, 0, 0, 0));
  if (source_standing) {
    forward_kinematics(source.skeleton, source_standing, Vec3(0.0f), rest_s.data(), unstand.data());
    for (Quat& q : unstand) q = glm::inverse(q);
  }
  const std::vector<BodyPart> parts = body_parts(target, nullptr);
  auto at = [&](BodyPart p) { return joint_of(parts, p); };
  const int spine = at(BodyPart::kSpine) >= 0 ? at(BodyPart::kSpine) : at(BodyPart::kChest);
  const int chest = at(BodyPart::kChest) >= 0 ? at(BodyPart::kChest) : at(BodyPart::kSpine);
  const int neck = at(BodyPart::kNeck) >= 0 ? at(BodyPart::kNeck) : at(BodyPart::kHead);
  const Region lower = region_of(rest_t, rest_s, map, at(BodyPart::kHips), spine, at(BodyPart::kUpperLegL),
                                 at(BodyPart::kUpperLegR)),
               upper = region_of(rest_t, rest_s, map, chest, neck, at(BodyPart::kUpperArmL), at(BodyPart::kUpperArmR));
  auto region = [&](int t) -> const Region* {  // a joint's region: its own part's, else its nearest named ancestor's
    for (int j = t; j >= 0; j = target.parents[j]) {
      const BodyPart p = parts[j];
      if (p == BodyPart::kNone) continue;
      const bool low = p == BodyPart::kHips || p == BodyPart::kSpine ||
                       (p >= BodyPart::kUpperLegL && p <= BodyPart::kToesL) || p >= BodyPart::kUpperLegR;
      return low ? &lower : &upper;
    }
    return nullptr;
  };
  // The nearest driven joint below t whose source joint hangs below `s`, -1 none.
  auto driven_below = [&](int t, int s) {
    int best = -1, best_hops = 1 << 30;
    for (int c = t + 1; c < nt; ++c) {  // depth-first order: descendants follow
      if (!is_descendant(target, c, t)) continue;
      const int sc = map.source_of[c];
      if (sc < 0 || !is_descendant(source.skeleton, sc, s)) continue;
      const int hops = hops_below(target, c, t);
      if (hops < best_hops) best = c, best_hops = hops;
    }
    return best;
  };
  std::vector<Quat> align(nt, Quat(1, 0, 0, 0)), span(nt, Quat(1, 0, 0, 0));
  std::vector<int> span_from(nt, -1);  // for an undriven joint between driven ones: the source joint above
  for (int t = 0; t < nt; ++t) {
    const int s = map.source_of[t];
    if (s < 0) {
      // Not driven; its turn passes on to a driven leaf below (CMU's Neck1
      // above Head). Between driven joints (our rig's shoulder, from a rig
      // without one) it spans them, laid along the source's bone from the
      // driven joint above to the one below: at rest under its parent, a
      // rest pose that does not stand would hold it every which way.
      if (target.parents[t] >= 0) align[t] = align[target.parents[t]];
      int above = target.parents[t];
      while (above >= 0 && map.source_of[above] < 0) above = target.parents[above];
      const int below = above >= 0 ? driven_below(t, map.source_of[above]) : -1;
      if (below >= 0) {
        span_from[t] = map.source_of[above];
        span[t] = lay_bone(rest_t[below] - rest_t[t], rest_s[map.source_of[below]] - rest_s[span_from[t]], region(t));
      }
      continue;
    }
    const int best = driven_below(t, s);
    if (best >= 0)
      align[t] = lay_bone(rest_t[best] - rest_t[t], rest_s[map.source_of[best]] - rest_s[s], region(t));
    else if (target.parents[t] >= 0)  // a head, hand or toe: no bone to lay, turned as its parent
      align[t] = align[target.parents[t]];
  }
  const int hips_t = hips_of(target);
  const int hips_s = map.source_of[hips_t] >= 0 ? map.source_of[hips_t] : 0;
  const float hs = source_standing ? hips_height(source.skeleton, rest_s) : leg_length(source.skeleton),
              ht = source_standing ? hips_height(target, rest_t) : leg_length(target);
  const float scale = hs > 1e-3f && ht > 1e-3f ? ht / hs : 1.0f;

  Clip c;
  c.skeleton = target;
  c.fps = source.fps;
  c.num_frames = source.num_frames;
  c.rotations.resize(static_cast<size_t>(c.num_frames) * nt);
  c.root_positions.resize(c.num_frames);
  std::vector<Vec3> ps(ns), pt(nt);
  std::vector<Quat> gs(ns), gt(nt);
  Vec3 start(0.0f);  // the source's hips in the first frame: strides scale about it, not the origin
  for (int f = 0; f < c.num_frames; ++f) {
    forward_kinematics(source.skeleton, source.frame_rotations(f), source.root_positions[f], ps.data(), gs.data());
    if (f == 0) start = ps[hips_s];
    Quat* local = c.frame_rotations(f);
    for (int t = 0; t < nt; ++t) {
      const int parent = target.parents[t], s = map.source_of[t];
      gt[t] = s >= 0              ? glm::normalize(gs[s] * unstand[s] * align[t])
              : span_from[t] >= 0 ? glm::normalize(gs[span_from[t]] * unstand[span_from[t]] * span[t])
              : parent >= 0       ? gt[parent]
                                  : Quat(1, 0, 0, 0);
      local[t] = parent >= 0 ? glm::normalize(glm::inverse(gt[parent]) * gt[t]) : gt[t];
    }
    // The hips at the source's height scaled by the rigs' leg lengths (or
    // standing hip heights), over the ground where RootPath says.
    const Vec3 h = ps[hips_s];
    const float across = root == RootPath::kUnder ? 1.0f : scale;
    const Vec3 hips(start.x + (h.x - start.x) * across, h.y * scale, start.z + (h.z - start.z) * across);
    forward_kinematics(target, local, Vec3(0.0f), pt.data(), nullptr);
    c.root_positions[f] = hips - pt[hips_t];
  }
  *out = std::move(c);
  return true;
}

std::vector<Vec3> first_frame_positions(const Clip& clip) {
  if (clip.num_frames <= 0) return {};
  std::vector<Vec3> p(clip.num_joints());
  forward_kinematics(clip.skeleton, clip.frame_rotations(0), clip.root_positions[0], p.data(), nullptr);
  return p;
}

bool retarget_by_names(const Clip& source, const Skeleton& target, Clip* out, int* driven,
                       std::vector<std::string>* warnings, std::string* error, RootPath root,
                       const Quat* source_standing) {
  const std::vector<Vec3> first = first_frame_positions(source);
  JointMap map;
  if (!auto_joint_map(source.skeleton, target, &map, warnings, error, first.empty() ? nullptr : &first)) return false;
  if (driven) *driven = driven_joints(map);
  return retarget_clip(source, target, map, out, error, root, source_standing);
}

}  // namespace mofa

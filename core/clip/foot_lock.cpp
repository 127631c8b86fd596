#include "clip/foot_lock.h"

#include <algorithm>
#include <cmath>

namespace mofa {
namespace {

constexpr int kEaseFrames = 6;    // a lock's offset fades over this many frames where no stance follows
constexpr int kSettleFrames = 4;  // a foot at rest stands as it is this many frames after it lands
constexpr float kReachCm = 2.0f;  // beyond the leg's length: a held ankle farther from the hip is let go

// Is j below `ankle` (a toe)?
bool below(const Skeleton& sk, int j, int ankle) {
  for (int a = sk.parents[j]; a >= 0; a = sk.parents[a])
    if (a == ankle) return true;
  return false;
}

// The first joint of a side's foot joints whose parent and grandparent exist.
int ankle_of(const Skeleton& sk, const std::vector<int>& joints) {
  for (int j : joints) {
    const int knee = sk.parents[j];
    if (knee > 0 && sk.parents[knee] >= 0) return j;
  }
  return -1;
}

// Moves frame f's ankle onto target by IK on its leg; the foot keeps its
// global orientation, or takes *foot when given.
void reach(const Skeleton& sk, int ankle, const Vec3& target, Quat* local, const Vec3& root,
           const Quat* foot = nullptr) {
  const int n = sk.num_joints();
  const int knee = sk.parents[ankle], hip = sk.parents[knee];
  std::vector<Vec3> p(n);
  std::vector<Quat> g(n);
  forward_kinematics(sk, local, root, p.data(), g.data());
  const Quat foot_global = foot ? *foot : g[ankle];
  const float l1 = glm::length(p[knee] - p[hip]), l2 = glm::length(p[ankle] - p[knee]);
  if (l1 < 1e-4f || l2 < 1e-4f) return;
  // 1. The knee: bend so the hip-ankle distance is the target's.
  const float d = std::clamp(glm::length(target - p[hip]), std::fabs(l1 - l2) + 1e-3f, l1 + l2 - 1e-3f);
  const Vec3 to_hip = glm::normalize(p[hip] - p[knee]), to_ankle = glm::normalize(p[ankle] - p[knee]);
  const float current = std::acos(std::clamp(glm::dot(to_hip, to_ankle), -1.0f, 1.0f));
  const float wanted = std::acos(std::clamp((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1.0f, 1.0f));
  Vec3 axis = glm::cross(to_hip, to_ankle);
  if (glm::length(axis) < 1e-5f) axis = g[knee] * Vec3(1, 0, 0);  // straight leg: bend about the knee's x
  axis = glm::normalize(axis);
  // Opening the interior angle turns the ankle away from the hip, about the bend axis.
  const Quat bend = quat_from_axis_angle(axis, wanted - current);
  const Quat knee_global = bend * g[knee];
  local[knee] = glm::normalize(glm::inverse(g[hip]) * knee_global);
  // 2. The hip: turn the chain onto the target.
  forward_kinematics(sk, local, root, p.data(), g.data());
  const Vec3 now = p[ankle] - p[hip], want = target - p[hip];
  if (glm::length(now) > 1e-4f && glm::length(want) > 1e-4f) {
    const Quat turn = quat_between(glm::normalize(now), glm::normalize(want));
    const Quat parent = sk.parents[hip] >= 0 ? g[sk.parents[hip]] : Quat(1, 0, 0, 0);
    local[hip] = glm::normalize(glm::inverse(parent) * (turn * g[hip]));
    forward_kinematics(sk, local, root, p.data(), g.data());
  }
  // 3. The foot keeps facing as it did.
  local[ankle] = glm::normalize(glm::inverse(g[knee]) * foot_global);
}

// Heel-off: the leg cannot reach where the ankle was held, so the foot turns
// about its planted toes (the heel lifts), as a captured foot rolls at the
// end of its stance, by the least angle that brings the ankle within the
// leg's length of the hip. False where even kMaxRollRad does not.
constexpr float kMaxRollRad = 1.2f;
bool roll_about_toes(const Vec3& toes, const Vec3& ankle, const Vec3& hip, float leg, Vec3* at, Quat* turn) {
  const Vec3 v = ankle - toes, w = hip - toes;
  Vec3 axis = glm::cross(v, w);
  if (glm::length(axis) < 1e-5f) return false;
  axis = glm::normalize(axis);
  auto ankle_after = [&](float a) { return toes + quat_from_axis_angle(axis, a) * v; };
  if (glm::length(ankle_after(kMaxRollRad) - hip) > leg) return false;
  float lo = 0.0f, hi = kMaxRollRad;  // the distance to the hip falls as the heel rises
  for (int i = 0; i < 20; ++i) {
    const float mid = 0.5f * (lo + hi);
    (glm::length(ankle_after(mid) - hip) > leg ? lo : hi) = mid;
  }
  *at = ankle_after(hi);
  *turn = quat_from_axis_angle(axis, hi);
  return true;
}

}  // namespace

bool lock_feet(const Clip& clip, const FootContacts& contacts, Clip* out, std::string* error,
               const std::vector<int>& pinned, const std::vector<FrameSpan>& rests) {
  const Skeleton& sk = clip.skeleton;
  if (contacts.num_frames != clip.num_frames) return *error = "the contacts are of another clip", false;
  Clip c = clip;
  const int n = sk.num_joints(), frames = c.num_frames;
  std::vector<char> is_pinned(frames, 0);
  for (int k : pinned)
    if (k >= 0 && k < frames) is_pinned[k] = 1;
  std::vector<Vec3> p(n);
  for (int side = 0; side < 2; ++side) {
    const int ankle = ankle_of(sk, side == 0 ? contacts.left_joints : contacts.right_joints);
    if (ankle < 0) return *error = "no leg (ankle, knee, hip) above the feet", false;
    std::vector<unsigned char> on = side == 0 ? contacts.left : contacts.right;
    std::vector<Vec3> ankle_at(frames), hip_at(frames);  // as the clip has them
    std::vector<Quat> foot_at(frames);                    // the foot's global orientation, the same
    const int knee = sk.parents[ankle], hip = sk.parents[knee];
    const float leg = glm::length(sk.offsets[knee]) + glm::length(sk.offsets[ankle]);  // hip to knee to ankle
    int toes = -1;  // the joint the ankle's bone ends at, if the side has one
    for (int j : side == 0 ? contacts.left_joints : contacts.right_joints)
      if (sk.parents[j] == ankle) toes = j;
    std::vector<Quat> rolled(frames);        // [f]: the foot's orientation while it rolls on its toes
    std::vector<float> rolled_share(frames, 0.0f);
    std::vector<Quat> g(n);
    for (int f = 0; f < frames; ++f) {
      forward_kinematics(sk, c.frame_rotations(f), c.root_positions[f], p.data(), g.data());
      ankle_at[f] = p[ankle], hip_at[f] = p[hip], foot_at[f] = g[ankle];
    }
    // Can frame f's leg reach where `anchor` had the ankle? A stance the body
    // walks away from (the model's foot creeping on while its root moves
    // on) would stretch the leg straight and lean it. A foot rolls on its
    // toes (below) as soon as the leg is straight where the hip has gone on
    // past its toes' side; elsewhere (at rest, where it stands flat, walking
    // backwards, no toes) it is held kReachCm further, the IK falling that short.
    std::vector<char> at_rest(frames, 0);
    for (const FrameSpan& r : rests)
      for (int f = std::max(r.first, 0); f <= std::min(r.last, frames - 1); ++f) at_rest[f] = 1;
    auto rolls = [&](int anchor, int f) {
      if (toes < 0 || at_rest[f]) return false;
      const Vec3 ahead = foot_at[anchor] * sk.offsets[toes], went = hip_at[f] - ankle_at[anchor];
      return ahead.x * went.x + ahead.z * went.z > 0.0f;
    };
    auto reaches = [&](int anchor, int f) {
      return glm::length(ankle_at[anchor] - hip_at[f]) <= leg + (rolls(anchor, f) ? 0.0f : kReachCm);
    };
    // At rest a foot that is down stays down; downs[i]: where rests[i]'s begins (past its end: none).
    std::vector<int> downs;
    for (const FrameSpan& r : rests) {
      const int last = std::min(r.last, frames - 1);
      int down = std::max(r.first, 0);
      while (down <= last && !on[down] && ankle_at[down].y - contacts.floor_cm[ankle] >= kDownCm) ++down;
      for (int f = down; f <= last; ++f) on[f] = 1;
      downs.push_back(down);
    }
    // Where the ankle should be moved by, per frame; `fixed` frames have
    // their offset decided: stances (held on their anchor) and pinned frames (0).
    std::vector<Vec3> offset(frames, Vec3(0.0f));
    std::vector<char> fixed(is_pinned);
    for (int a = 0; a < frames;) {
      if (!on[a]) {
        ++a;
        continue;
      }
      int b = a;
      while (b + 1 < frames && on[b + 1]) ++b;
      // The stance stands where it begins, or where its first pinned frame
      // has the ankle, for as long as the leg reaches it; then, after
      // kEaseFrames of easing, it stands again where the foot is then.
      for (int s0 = a; b > a && s0 <= b;) {
        int anchor = s0;
        for (int f = s0; f <= b; ++f) {
          if (is_pinned[f]) {
            anchor = f;
            break;
          }
        }
        if (!reaches(anchor, s0)) anchor = s0;
        int e = s0;
        while (e + 1 <= b && reaches(anchor, e + 1)) ++e;
        for (int f = s0; f <= e; ++f) {
          offset[f] = is_pinned[f] ? Vec3(0.0f) : ankle_at[anchor] - ankle_at[f];
          fixed[f] = 1;
        }
        // Past it the toes stay where they were and the heel lifts, while
        // that reaches; then the foot's own orientation eases back.
        int end = e;
        if (e < b && rolls(anchor, e + 1)) {
          const Vec3 toes_at = ankle_at[anchor] + foot_at[e] * sk.offsets[toes];
          for (int f = e + 1; f <= b && !is_pinned[f]; ++f) {
            Vec3 at;
            Quat turn;
            if (!roll_about_toes(toes_at, ankle_at[anchor], hip_at[f], leg, &at, &turn)) break;
            offset[f] = at - ankle_at[f];
            fixed[f] = 1;
            rolled[f] = glm::normalize(turn * foot_at[e]);
            rolled_share[f] = 1.0f;
            end = f;
          }
          // (Not into the next stance, which stands as the model has its foot.)
          for (int k = 1; end > e && k <= kEaseFrames && end + k < frames && !fixed[end + k] &&
                          (end + k <= b || !on[end + k]);
               ++k) {
            rolled[end + k] = rolled[end];
            rolled_share[end + k] = 1.0f - static_cast<float>(k) / (kEaseFrames + 1);
          }
        }
        s0 = end + 1 + kEaseFrames;
      }
      a = b + 1;
    }
    // Between fixed frames the offset eases from one to the next
    // (smoothstep), so a foot lifts from where it stood and lands where it
    // will stand, with no jump at either end; before the first and after
    // the last it fades out over kEaseFrames.
    for (int f = 0; f < frames;) {
      if (fixed[f]) {
        ++f;
        continue;
      }
      int e = f;
      while (e + 1 < frames && !fixed[e + 1]) ++e;
      const int before = f - 1, after = e + 1;  // fixed neighbours, or out of the clip
      for (int g = f; g <= e; ++g) {
        auto smooth = [](float t) { return t * t * (3.0f - 2.0f * t); };
        if (before >= 0 && after < frames) {
          const float t = smooth(static_cast<float>(g - before) / (after - before));
          offset[g] = offset[before] * (1.0f - t) + offset[after] * t;
        } else if (before >= 0) {
          offset[g] = offset[before] * (1.0f - smooth(std::min(1.0f, static_cast<float>(g - before) / kEaseFrames)));
        } else if (after < frames) {
          offset[g] = offset[after] * (1.0f - smooth(std::min(1.0f, static_cast<float>(after - g) / kEaseFrames)));
        }
      }
      f = e + 1;
    }
    // At rest the whole foot stands: from kSettleFrames after it comes down
    // (a heel strike rolls flat first) it keeps that frame's global
    // orientation, and the joints below the ankle their rotations, to the
    // rest's end; after it the model's come back over kEaseFrames.
    std::vector<int> hold(frames, -1);     // [f]: the frame whose foot f takes, or -1
    std::vector<float> share(frames, 0);  // [f]: how much of it
    for (size_t i = 0; i < rests.size(); ++i) {
      const int last = std::min(rests[i].last, frames - 1), down = downs[i];
      if (down > last) continue;
      const int from = std::min(down + kSettleFrames, last);
      for (int f = from; f <= std::min(last + kEaseFrames, frames - 1); ++f) {
        if (f > last && hold[f] >= 0) break;
        hold[f] = from;
        share[f] = f <= last ? 1.0f : 1.0f - static_cast<float>(f - last) / (kEaseFrames + 1);
      }
    }
    for (int f = 0; f < frames; ++f) {
      if (is_pinned[f] || (hold[f] < 0 && rolled_share[f] == 0.0f && glm::length(offset[f]) < 1e-4f)) continue;
      Quat foot = rolled_share[f] > 0.0f ? slerp(foot_at[f], rolled[f], rolled_share[f]) : foot_at[f];
      if (hold[f] >= 0) {
        foot = slerp(foot, foot_at[hold[f]], share[f]);
        // The toes as the input has them: the other side's lock never touches them.
        for (int j = 0; j < n; ++j)
          if (below(sk, j, ankle))
            c.frame_rotations(f)[j] = slerp(clip.frame_rotations(f)[j], clip.frame_rotations(hold[f])[j], share[f]);
      }
      reach(sk, ankle, ankle_at[f] + offset[f], c.frame_rotations(f), c.root_positions[f], &foot);
    }
  }
  *out = std::move(c);
  return true;
}

bool generated_contacts(const Clip& clip, const std::vector<float>& contact_prob, FootContacts* out,
                        std::string* error) {
  return contact_prob.empty()
             ? foot_contacts(clip, ContactParams{}, out, error)
             : contacts_from_probabilities(clip, contact_prob, ContactHysteresis{}, out, error);
}

bool lock_generated_feet(const Clip& clip, const std::vector<float>& contact_prob, Clip* out,
                         std::string* error, const std::vector<int>& pinned, const std::vector<FrameSpan>& rests) {
  FootContacts contacts;
  if (!generated_contacts(clip, contact_prob, &contacts, error)) return false;
  return lock_feet(clip, contacts, out, error, pinned, rests);
}

}  // namespace mofa

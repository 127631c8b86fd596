#include "clip/foot_lock.h"

#include <algorithm>
#include <cmath>

namespace mofa {
namespace {

constexpr int kEaseFrames = 6;    // a lock's offset fades over this many frames where no stance follows
constexpr int kSettleFrames = 4;  // a foot at rest stands as it is this many frames after it lands
constexpr float kReachCm = 2.0f;  // beyond the leg's length: a held ankle farther from the hip is let go
constexpr float kLiftCm = 6.0f, kLiftShare = 0.3f;  // a step the lock takes lifts the foot by this share of it, at most
constexpr float kStepToCm = 3.0f;  // where the clip stands of itself, a held foot farther from its own steps there

// Where a foot does not roll on its toes (strafing, walking backwards,
// turning tightly, at rest) the pelvis may sink this far so that its leg
// reaches the foot it holds, easing in and out over kSinkEaseFrames: the
// model walks those on nearly straight legs, which reach a planted foot for
// a frame or two.
constexpr float kSinkCm = 10.0f;
constexpr int kSinkEaseFrames = 12;
// A foot rolling on its toes as far as it goes may hold them while the
// pelvis sinks up to this far, the least that reaches (a captured pelvis is
// lowest with both feet down): at a brisk walk the model's stride outruns
// its legs, and its toes would leave the floor frames before the other
// foot lands.
constexpr float kRollSinkCm = 5.0f;
// The IK's leg straightens softly (Nicholas's soft IK): it approaches the
// last kSoftReachCm of its length exponentially, so that a target at or
// past its reach does not snap the knee straight for a frame and back (a
// knee jolt of 40-90 m/s^2 where a held foot is at the edge of reach:
// strafing, stepping at a brisk walk). The price: a held ankle (or rolling
// toes) that far out comes up to kSoftReachCm / e (0.74 cm) short of where
// it is held.
constexpr float kSoftReachCm = 2.0f;
// A leg the clip has within kStraightRad of straight has no bending plane
// of its own; from twice that it keeps its own.
constexpr float kStraightRad = 0.1f;
// How far under the floor a foot joint may go before the lock lifts it.
constexpr float kFloorSlackCm = 2.0f;

// How far the hip must sink for an ankle at `at` to be within `reach` of
// it (0 where it already is); past kSinkCm (or with the ankle farther out
// than `reach` on the ground) kSinkCm + 1.
float sink_to_reach(const Vec3& at, const Vec3& hip, float reach) {
  const float h2 = (at.x - hip.x) * (at.x - hip.x) + (at.z - hip.z) * (at.z - hip.z);
  if (h2 >= reach * reach) return kSinkCm + 1.0f;
  return std::max(0.0f, hip.y - at.y - std::sqrt(reach * reach - h2));
}

float smooth(float t) { return t * t * (3.0f - 2.0f * t); }  // smoothstep on [0, 1]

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
  const float soft_from = l1 + l2 - kSoftReachCm;
  float d = glm::length(target - p[hip]);
  if (d > soft_from) d = l1 + l2 - kSoftReachCm * std::exp(-(d - soft_from) / kSoftReachCm);
  d = std::clamp(d, std::fabs(l1 - l2) + 1e-3f, l1 + l2 - 1e-3f);
  const Vec3 to_hip = glm::normalize(p[hip] - p[knee]), to_ankle = glm::normalize(p[ankle] - p[knee]);
  const float current = std::acos(std::clamp(glm::dot(to_hip, to_ankle), -1.0f, 1.0f));
  const float flexion = 3.14159265f - current;  // the clip's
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
  // 3. Where the clip has the leg nearly straight, the knee's direction is
  // noise, and step 1 may bend it backwards or sideways, flipping from one
  // frame to the next (a knee jolt of 100+ m/s^2): the whole leg turns about
  // the hip-ankle line, which moves no ankle, until the knee points where
  // the toes do.
  const float twist = 1.0f - smooth(std::clamp((flexion - kStraightRad) / kStraightRad, 0.0f, 1.0f));
  int toes = -1;
  for (int j = 0; j < n && toes < 0; ++j)
    if (sk.parents[j] == ankle) toes = j;
  if (twist > 0.0f && toes >= 0 && glm::length(p[ankle] - p[hip]) > 1e-3f) {
    const Vec3 u = glm::normalize(p[ankle] - p[hip]);
    const auto across = [&](const Vec3& v) { return v - glm::dot(v, u) * u; };  // v's part off the line
    const Vec3 k = across(p[knee] - p[hip]), fwd = across(foot_global * sk.offsets[toes]);
    if (glm::length(k) > 1e-4f && glm::length(fwd) > 1e-4f) {
      const Vec3 a = glm::normalize(k), b = glm::normalize(fwd);
      const float angle = std::atan2(glm::dot(glm::cross(a, b), u), glm::dot(a, b));
      const Quat parent = sk.parents[hip] >= 0 ? g[sk.parents[hip]] : Quat(1, 0, 0, 0);
      local[hip] = glm::normalize(glm::inverse(parent) * (quat_from_axis_angle(u, twist * angle) * g[hip]));
      forward_kinematics(sk, local, root, p.data(), g.data());
    }
  }
  // 4. The foot keeps facing as it did.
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

// One side's leg and what the lock decides for it.
struct Leg {
  int ankle = -1, hip = -1, toes = -1;  // toes: the joint the ankle's bone ends at, if any
  float length = 0.0f;                             // hip to knee to ankle
  std::vector<unsigned char> on;                   // in contact (at rest: from the first frame down)
  std::vector<Vec3> ankle_at, hip_at;              // as the clip has them
  std::vector<Quat> foot_at;                       // the foot's global orientation, the same
  std::vector<int> downs;                          // where each rest's stance begins (past its end: none)
  std::vector<char> cut;                           // [f]: a held stance ends at f at the latest (a step)
  std::vector<char> lands;                         // [f]: a swing cut short lands at f (land_early) ...
  std::vector<Vec3> land_at;                       // ... with the ankle here
  // Decided by place_stances: where the ankle should be moved by, per
  // frame; `fixed` frames have it decided (stances held on their anchor,
  // pinned frames: 0); a rolling foot's orientation and how much of it.
  std::vector<Vec3> offset;
  std::vector<char> fixed;
  std::vector<Quat> rolled;
  std::vector<float> rolled_share;
};

struct LockInputs {
  const Skeleton& sk;
  const std::vector<Vec3>& root;  // the clip's root (pelvis) positions
  const std::vector<char>& pinned;
  const std::vector<char>& at_rest;
  const std::vector<int>& stands_from;  // [f]: in a rest, the frame the clip stands still from, or -1
};

// Where a foot lands after a step it had to take inside the model's contact
// (the model slid it along the ground): the model's ankle moved on by where
// the body goes in the next kLeadFrames, at most kMaxLeadCm, as a stepping
// foot lands ahead of the hip, and kept to its own side of the body.
constexpr int kLeadFrames = 3;
constexpr float kMaxLeadCm = 15.0f, kSideCm = 5.0f;
Vec3 landing(const Leg& leg, const LockInputs& in, int f) {
  const int frames = static_cast<int>(leg.ankle_at.size());
  Vec3 lead = leg.hip_at[std::min(f + kLeadFrames, frames - 1)] - leg.hip_at[f];
  lead.y = 0.0f;
  if (glm::length(lead) > kMaxLeadCm) lead *= kMaxLeadCm / glm::length(lead);
  Vec3 side = leg.hip_at[f] - in.root[f];
  side.y = 0.0f;
  if (glm::length(side) < 1e-4f) return leg.ankle_at[f] + lead;
  side = glm::normalize(side);
  const float own = glm::dot(leg.ankle_at[f] - in.root[f], side);
  const Vec3 at = leg.ankle_at[f] + lead;
  const float lateral = glm::dot(at - in.root[f], side), least = std::min(kSideCm, own);
  return lateral < least ? at + side * (least - lateral) : at;
}

// Holds each contact span of `leg` on anchors: where it begins, or where
// its first pinned frame has the ankle, for as long as the leg reaches
// (and, walking forward, rolls on its toes after that); then, after a step
// of kEaseFrames, it stands again where the foot lands. leg.cut ends a held
// stance early (the other foot's step comes next).
void place_stances(Leg& leg, const LockInputs& in) {
  const Skeleton& sk = in.sk;
  const int frames = static_cast<int>(leg.on.size());
  leg.offset.assign(frames, Vec3(0.0f));
  leg.fixed = in.pinned;
  leg.rolled.assign(frames, Quat(1, 0, 0, 0));
  leg.rolled_share.assign(frames, 0.0f);
  // Can frame f's leg reach an ankle held at `at` (frame `anchor`'s foot)?
  // A stance the body walks away from (the model's foot creeping on while
  // its root moves on) would stretch the leg straight and lean it. A foot
  // rolls on its toes (below) as soon as the leg is straight where the hip
  // has gone on past its toes' side; elsewhere (at rest, where it stands
  // flat, walking backwards or sideways, no toes) it is held as long as the
  // pelvis sinking kSinkCm would reach it, and kReachCm further, the IK
  // falling that short.
  auto rolls = [&](const Vec3& at, int anchor, int f) {
    if (leg.toes < 0 || in.at_rest[f]) return false;
    const Vec3 ahead = leg.foot_at[anchor] * sk.offsets[leg.toes], went = leg.hip_at[f] - at;
    return ahead.x * went.x + ahead.z * went.z > 0.0f;
  };
  auto reaches = [&](const Vec3& at, int anchor, int f) {
    if (rolls(at, anchor, f)) return glm::length(at - leg.hip_at[f]) <= leg.length;
    return sink_to_reach(at, leg.hip_at[f], leg.length + kReachCm) <= kSinkCm;
  };
  for (int a = 0; a < frames;) {
    if (!leg.on[a]) {
      ++a;
      continue;
    }
    int b = a;
    while (b + 1 < frames && leg.on[b + 1]) ++b;
    for (int s0 = a; b > a && s0 <= b;) {
      int anchor = s0;
      for (int f = s0; f <= b; ++f) {
        if (in.pinned[f]) {
          anchor = f;
          break;
        }
      }
      // A step inside the contact lands ahead of the body, or where the clip
      // will stand if it is about to.
      Vec3 at = anchor == s0 && leg.lands[s0] ? leg.land_at[s0]
                : anchor != s0 || s0 == a  ? leg.ankle_at[anchor]
                : in.stands_from[s0] >= 0 ? leg.ankle_at[in.stands_from[s0]]
                                          : landing(leg, in, s0);
      if (!reaches(at, anchor, s0)) anchor = s0, at = leg.ankle_at[s0];
      int e = s0;
      while (e + 1 <= b && !leg.cut[e] && reaches(at, anchor, e + 1)) ++e;
      for (int f = s0; f <= e; ++f) {
        leg.offset[f] = in.pinned[f] ? Vec3(0.0f) : at - leg.ankle_at[f];
        leg.fixed[f] = 1;
      }
      // Past it the toes stay where they were and the heel lifts, while
      // that reaches; then the foot's own orientation eases back.
      int end = e;
      if (e < b && !leg.cut[e] && rolls(at, anchor, e + 1)) {
        const Vec3 toes_at = at + leg.foot_at[e] * sk.offsets[leg.toes];
        for (int f = e + 1; f <= b && !in.pinned[f] && !leg.cut[f - 1]; ++f) {
          Vec3 to;
          Quat turn;
          auto roll = [&](float sink) {
            return roll_about_toes(toes_at, at, leg.hip_at[f] - Vec3(0.0f, sink, 0.0f), leg.length, &to, &turn);
          };
          if (!roll(0.0f)) {
            if (!roll(kRollSinkCm)) break;
            float lo = 0.0f, hi = kRollSinkCm;  // the least sink that reaches, the foot rolled as far as it goes
            for (int i = 0; i < 12; ++i) (roll(0.5f * (lo + hi)) ? hi : lo) = 0.5f * (lo + hi);
            roll(hi);
          }
          leg.offset[f] = to - leg.ankle_at[f];
          leg.fixed[f] = 1;
          leg.rolled[f] = glm::normalize(turn * leg.foot_at[e]);
          leg.rolled_share[f] = 1.0f;
          end = f;
        }
        // (Not into the next stance, which stands as the model has its foot.)
        for (int k = 1; end > e && k <= kEaseFrames && end + k < frames && !leg.fixed[end + k] &&
                        (end + k <= b || !leg.on[end + k]);
             ++k) {
          leg.rolled[end + k] = leg.rolled[end];
          leg.rolled_share[end + k] = 1.0f - static_cast<float>(k) / (kEaseFrames + 1);
        }
      }
      s0 = end + 1 + kEaseFrames;
    }
    a = b + 1;
  }
}

// The first frame from `from` on where neither foot stands and one of them
// is in the model's contact (a step the lock takes), or -1.
int first_double_step(const Leg& l, const Leg& r, int from) {
  for (int f = std::max(from, 0); f < static_cast<int>(l.on.size()); ++f)
    if (!l.fixed[f] && !r.fixed[f] && (l.on[f] || r.on[f])) return f;
  return -1;
}

// Where the step (the frames not held) that frame f is in began.
int step_began(const Leg& leg, int f) {
  while (f > 0 && !leg.fixed[f - 1]) --f;
  return f;
}

// Lets x step earlier, so that it stands again by frame f, where the other
// foot is not standing: its held stance before f then ends kEaseFrames + 1
// earlier than that. False where that stance began too late for it.
bool step_before(Leg& x, int f, const LockInputs& in) {
  if (!x.on[f] || x.fixed[f]) return false;
  const int gap = step_began(x, f);
  if (gap == 0 || !x.on[gap - 1] || in.pinned[gap - 1]) return false;
  int held = gap - 1;
  while (held > 0 && x.fixed[held - 1] && x.on[held - 1]) --held;  // the stance before it
  const int last = f - kEaseFrames - 1;
  if (last < held || last >= gap - 1) return false;
  x.cut[last] = 1;
  place_stances(x, in);
  return true;
}

// Where one foot has to step (its leg no longer reaches where it stands)
// while the model still has the other in the air, neither would stand: the
// model's swing is slower than its body (strafing, backwards, tight turns).
// The other's swing is cut short instead (it has moved kEaseFrames at the
// least): it lands at frame f where the model would have put it relative to
// the body (its landing moved back by how far the hip goes until then, and
// in towards the hip as far as the leg needs to reach it) and stands from
// there. False where the swing has no landing in the clip, holds a pinned
// frame, is a run's flight (x in the air too) or is already that short.
constexpr int kLateLandFrames = 5;  // a swing that would land sooner than this is left as it is
bool land_early(Leg& y, const Leg& x, int f, const LockInputs& in) {
  const int frames = static_cast<int>(y.on.size());
  if (y.on[f] || y.fixed[f] || in.at_rest[f]) return false;
  int l = f, r = f;
  while (l > 0 && !y.on[l - 1]) --l;
  while (r + 1 < frames && !y.on[r + 1]) ++r;
  if (l == 0 || r + 1 >= frames || r + 1 - f < kLateLandFrames) return false;
  for (int k = l; k <= r + 1; ++k)
    if (in.pinned[k] || (k <= r && !x.on[k])) return false;
  const int at = std::max(f, step_began(y, f) + kEaseFrames);
  if (at > r) return false;
  const Vec3 hip = y.hip_at[at];
  const Vec3 model = y.ankle_at[r + 1] - (y.hip_at[r + 1] - hip);
  auto spot = [&](float t) {  // t of the way in towards the hip, on the landing's height
    return Vec3(model.x + t * (hip.x - model.x), y.ankle_at[r + 1].y, model.z + t * (hip.z - model.z));
  };
  float lo = 0.0f, hi = 1.0f;
  if (sink_to_reach(spot(0.0f), hip, y.length) > kSinkCm) {
    for (int i = 0; i < 20; ++i) {
      const float mid = 0.5f * (lo + hi);
      (sink_to_reach(spot(mid), hip, y.length) > kSinkCm ? lo : hi) = mid;
    }
  } else {
    hi = 0.0f;
  }
  for (int k = at; k <= r; ++k) y.on[k] = 1;
  y.lands[at] = 1;
  y.land_at[at] = spot(hi);
  place_stances(y, in);
  return true;
}

// No foot through the floor of a generated clip (y = 0, where
// canonicalised capture stands: its walks' toes come within 1.7 cm of it,
// 19 clips in 20). The model sinks a foot up to 15 cm into it on tight
// turns and runs, and a held foot stays where the model put it; each leg
// lifts its lowest foot joint to kFloorSlackCm under the floor, the foot's
// orientation kept. Not on pinned frames.
void lift_onto_floor(const FootContacts& contacts, const std::vector<int>& pinned, Clip* c) {
  const Skeleton& sk = c->skeleton;
  const int ankles[2] = {ankle_of(sk, contacts.left_joints), ankle_of(sk, contacts.right_joints)};
  std::vector<Vec3> p(sk.num_joints());
  std::vector<Quat> g(sk.num_joints());
  for (int f = 0; f < c->num_frames; ++f) {
    if (std::find(pinned.begin(), pinned.end(), f) != pinned.end()) continue;
    forward_kinematics(sk, c->frame_rotations(f), c->root_positions[f], p.data(), g.data());
    for (int side = 0; side < 2; ++side) {
      float lift = 0.0f;
      for (int j : side == 0 ? contacts.left_joints : contacts.right_joints)
        lift = std::max(lift, -kFloorSlackCm - p[j].y);
      if (lift > 0.0f)
        reach(sk, ankles[side], p[ankles[side]] + Vec3(0.0f, lift, 0.0f), c->frame_rotations(f),
              c->root_positions[f]);
    }
  }
}

}  // namespace

bool lock_feet(const Clip& clip, const FootContacts& contacts, Clip* out, std::string* error,
               const std::vector<int>& pinned, const std::vector<FrameSpan>& rests,
               const std::vector<FrameSpan>& standing) {
  const Skeleton& sk = clip.skeleton;
  if (contacts.num_frames != clip.num_frames) return *error = "the contacts are of another clip", false;
  Clip c = clip;
  const int n = sk.num_joints(), frames = c.num_frames;
  std::vector<char> is_pinned(frames, 0), at_rest(frames, 0);
  for (int k : pinned)
    if (k >= 0 && k < frames) is_pinned[k] = 1;
  for (const FrameSpan& r : rests)
    for (int f = std::max(r.first, 0); f <= std::min(r.last, frames - 1); ++f) at_rest[f] = 1;
  std::vector<int> stands_from(frames, -1);
  for (const FrameSpan& s : standing) {
    if (s.first < 0 || s.first >= frames) continue;
    int f = std::min(s.last, frames - 1);
    for (; f >= 0 && (f >= s.first || at_rest[f]); --f) stands_from[f] = s.first;
  }
  const LockInputs in{sk, c.root_positions, is_pinned, at_rest, stands_from};
  std::vector<Vec3> p(n);
  std::vector<Quat> g(n);
  Leg legs[2];
  for (int side = 0; side < 2; ++side) {
    Leg& leg = legs[side];
    const std::vector<int>& joints = side == 0 ? contacts.left_joints : contacts.right_joints;
    leg.ankle = ankle_of(sk, joints);
    if (leg.ankle < 0) return *error = "no leg (ankle, knee, hip) above the feet", false;
    const int knee = sk.parents[leg.ankle];
    leg.hip = sk.parents[knee];
    leg.length = glm::length(sk.offsets[knee]) + glm::length(sk.offsets[leg.ankle]);
    for (int j : joints)
      if (sk.parents[j] == leg.ankle) leg.toes = j;
    leg.on = side == 0 ? contacts.left : contacts.right;
    leg.ankle_at.resize(frames), leg.hip_at.resize(frames), leg.foot_at.resize(frames);
    for (int f = 0; f < frames; ++f) {
      forward_kinematics(sk, c.frame_rotations(f), c.root_positions[f], p.data(), g.data());
      leg.ankle_at[f] = p[leg.ankle], leg.hip_at[f] = p[leg.hip], leg.foot_at[f] = g[leg.ankle];
    }
    // At rest a foot that is down stays down.
    for (const FrameSpan& r : rests) {
      const int last = std::min(r.last, frames - 1);
      int down = std::max(r.first, 0);
      while (down <= last && !leg.on[down] && leg.ankle_at[down].y - contacts.floor_cm[leg.ankle] >= kDownCm)
        ++down;
      for (int f = down; f <= last; ++f) leg.on[f] = 1;
      leg.downs.push_back(down);
    }
    leg.cut.assign(frames, 0);
    leg.lands.assign(frames, 0);
    leg.land_at.assign(frames, Vec3(0.0f));
    place_stances(leg, in);
  }
  // Where the clip stands of itself (its feet still), a foot held farther
  // from where the clip has it steps there, landing on the span's first
  // frame: the body then stands on its own feet, not on the last steps'
  // (a stop held them a stride apart, the trailing leg stretched back).
  for (const FrameSpan& s : standing) {
    const int f = s.first, cut = f - 1 - kEaseFrames;
    if (cut < 0 || f >= frames) continue;
    for (Leg& leg : legs) {
      if (!leg.fixed[f] || !leg.on[cut] || glm::length(leg.offset[f]) <= kStepToCm) continue;
      leg.cut[cut] = 1;
      for (size_t i = 0; i < rests.size(); ++i)
        if (rests[i].first <= f && f <= rests[i].last) leg.downs[i] = std::max(leg.downs[i], f);
      place_stances(leg, in);
    }
  }
  // Where the model slides both feet at once (a shuffle: it keeps them in
  // contact while the body walks on, strafing or backwards), the steps the
  // lock takes would overlap and neither foot would stand; the one whose
  // step began first steps earlier instead, so that it stands again before
  // the other's step. Where one steps while the model has the other in the
  // air, that swing lands early (land_early).
  for (int f = first_double_step(legs[0], legs[1], 0), tries = 0; f >= 0 && tries < frames; ++tries) {
    Leg &l = legs[0], &r = legs[1];
    if (l.on[f] != r.on[f]) {  // one steps while the other is in the air
      const Leg& x = l.on[f] ? l : r;
      if (!land_early(l.on[f] ? r : l, x, f, in)) ++f;
      f = first_double_step(l, r, f);
      continue;
    }
    const int gl = step_began(l, f), gr = step_began(r, f);
    Leg& first = gl <= gr ? l : r;
    Leg& second = gl <= gr ? r : l;
    const int other_gap = gl <= gr ? gr : gl;  // the other's step begins here
    if (step_before(first, other_gap, in) || step_before(second, std::min(gl, gr), in)) {
      f = first_double_step(l, r, std::min(gl, gr) - kEaseFrames - 1);
    } else {
      while (f < frames && !l.fixed[f] && !r.fixed[f]) ++f;
      f = first_double_step(l, r, f);
    }
  }
  for (int side = 0; side < 2; ++side) {
    Leg& leg = legs[side];
    std::vector<Vec3>& offset = leg.offset;
    // Between fixed frames the offset eases from one to the next
    // (smoothstep), so a foot lifts from where it stood and lands where it
    // will stand, with no jump at either end; a step inside the model's
    // contact (which would slide the foot along the ground) lifts it in an
    // arc. Before the first and after the last it fades out over kEaseFrames.
    for (int f = 0; f < frames;) {
      if (leg.fixed[f]) {
        ++f;
        continue;
      }
      int e = f;
      while (e + 1 < frames && !leg.fixed[e + 1]) ++e;
      const int before = f - 1, after = e + 1;  // fixed neighbours, or out of the clip
      bool sliding = before >= 0 && after < frames;
      for (int k = f; k <= e; ++k) sliding = sliding && leg.on[k];
      float lift = 0.0f;
      if (sliding) {
        Vec3 d = leg.ankle_at[after] + offset[after] - leg.ankle_at[before] - offset[before];
        d.y = 0.0f;
        lift = std::min(kLiftCm, kLiftShare * glm::length(d));
      }
      for (int k = f; k <= e; ++k) {
        if (before >= 0 && after < frames) {
          const float t = static_cast<float>(k - before) / (after - before), arc = std::sin(3.14159265f * t);
          offset[k] = offset[before] * (1.0f - smooth(t)) + offset[after] * smooth(t) + Vec3(0, lift * arc * arc, 0);
        } else if (before >= 0) {
          offset[k] = offset[before] * (1.0f - smooth(std::min(1.0f, static_cast<float>(k - before) / kEaseFrames)));
        } else if (after < frames) {
          offset[k] = offset[after] * (1.0f - smooth(std::min(1.0f, static_cast<float>(after - k) / kEaseFrames)));
        }
      }
      f = e + 1;
    }
  }
  // The pelvis sinks where a leg cannot reach its foot otherwise (at most
  // kSinkCm), easing in and out over kSinkEaseFrames (the most any frame
  // near needs, faded by how near), and not on pinned frames.
  std::vector<float> need(frames, 0.0f), sink(frames, 0.0f);
  for (const Leg& leg : legs)
    for (int f = 0; f < frames; ++f)
      need[f] = std::max(
          need[f], std::min(kSinkCm, sink_to_reach(leg.ankle_at[f] + leg.offset[f], leg.hip_at[f], leg.length)));
  for (int f = 0; f < frames; ++f) {
    float keep = 1.0f;  // 0 on a pinned frame, easing back to 1 kSinkEaseFrames + 1 away
    for (int k = std::max(0, f - kSinkEaseFrames); k <= std::min(frames - 1, f + kSinkEaseFrames); ++k) {
      const float t = smooth(1.0f - static_cast<float>(std::abs(k - f)) / (kSinkEaseFrames + 1));
      sink[f] = std::max(sink[f], need[k] * t);
      if (is_pinned[k]) keep = std::min(keep, 1.0f - t);
    }
    sink[f] *= keep;
  }
  for (int f = 0; f < frames; ++f) c.root_positions[f].y -= sink[f];
  for (int side = 0; side < 2; ++side) {
    Leg& leg = legs[side];
    const std::vector<Vec3>& offset = leg.offset;
    // At rest the whole foot stands: from kSettleFrames after it comes down
    // (a heel strike rolls flat first) it keeps that frame's global
    // orientation, and the joints below the ankle their rotations, to the
    // rest's end; after it the model's come back over kEaseFrames.
    std::vector<int> hold(frames, -1);    // [f]: the frame whose foot f takes, or -1
    std::vector<float> share(frames, 0);  // [f]: how much of it
    for (size_t i = 0; i < rests.size(); ++i) {
      const int last = std::min(rests[i].last, frames - 1), down = leg.downs[i];
      if (down > last) continue;
      const int from = std::min(down + kSettleFrames, last);
      for (int f = from; f <= std::min(last + kEaseFrames, frames - 1); ++f) {
        if (f > last && hold[f] >= 0) break;
        hold[f] = from;
        share[f] = f <= last ? 1.0f : 1.0f - static_cast<float>(f - last) / (kEaseFrames + 1);
      }
    }
    for (int f = 0; f < frames; ++f) {
      if (is_pinned[f] ||
          (hold[f] < 0 && leg.rolled_share[f] == 0.0f && glm::length(offset[f]) < 1e-4f && sink[f] == 0.0f))
        continue;
      Quat foot = leg.rolled_share[f] > 0.0f ? slerp(leg.foot_at[f], leg.rolled[f], leg.rolled_share[f]) : leg.foot_at[f];
      if (hold[f] >= 0) {
        foot = slerp(foot, leg.foot_at[hold[f]], share[f]);
        // The toes as the input has them: the other side's lock never touches them.
        for (int j = 0; j < n; ++j)
          if (below(sk, j, leg.ankle))
            c.frame_rotations(f)[j] = slerp(clip.frame_rotations(f)[j], clip.frame_rotations(hold[f])[j], share[f]);
      }
      reach(sk, leg.ankle, leg.ankle_at[f] + offset[f], c.frame_rotations(f), c.root_positions[f], &foot);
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
                         std::string* error, const std::vector<int>& pinned, const std::vector<FrameSpan>& rests,
                         const std::vector<FrameSpan>& standing) {
  FootContacts contacts;
  if (!generated_contacts(clip, contact_prob, &contacts, error)) return false;
  if (!lock_feet(clip, contacts, out, error, pinned, rests, standing)) return false;
  lift_onto_floor(contacts, pinned, out);
  return true;
}

}  // namespace mofa

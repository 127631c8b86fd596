#include "character/mannequin.h"

#include <algorithm>
#include <cmath>

#include "character/surface_nets.h"
#include "retarget/joint_map.h"
#include "retarget/retarget.h"

namespace mofa {
namespace {

using P = BodyPart;

bool is_left(P p) { return p >= P::kShoulderL && p <= P::kToesL; }
P mirror(P p) {
  if (p >= P::kShoulderL && p <= P::kToesL) return static_cast<P>(static_cast<int>(p) + 8);
  if (p >= P::kShoulderR && p <= P::kToesR) return static_cast<P>(static_cast<int>(p) - 8);
  return p;
}
// Left-side parts by their right-side twin's name: one table for both sides.
P left_of(P p) { return is_left(p) || p < P::kShoulderL ? p : mirror(p); }

// The parts a part's bones run to, in the order tried (a rig without
// shoulder joints hangs the arms from the chest).
std::vector<P> next_parts(P p) {
  switch (p) {
    case P::kHips: return {P::kSpine, P::kUpperLegL, P::kUpperLegR};
    case P::kSpine: return {P::kChest};
    case P::kChest: return {P::kNeck, P::kShoulderL, P::kShoulderR};
    case P::kNeck: return {P::kHead};
    case P::kShoulderL: return {P::kUpperArmL};
    case P::kShoulderR: return {P::kUpperArmR};
    case P::kUpperArmL: return {P::kLowerArmL};
    case P::kUpperArmR: return {P::kLowerArmR};
    case P::kLowerArmL: return {P::kHandL};
    case P::kLowerArmR: return {P::kHandR};
    case P::kUpperLegL: return {P::kLowerLegL};
    case P::kUpperLegR: return {P::kLowerLegR};
    case P::kLowerLegL: return {P::kFootL};
    case P::kLowerLegR: return {P::kFootR};
    case P::kFootL: return {P::kToesL};
    case P::kFootR: return {P::kToesR};
    default: return {};
  }
}
// Where a missing part's bones go instead: its own next parts.
P skip_to(P p) {
  switch (p) {
    case P::kSpine: return P::kChest;
    case P::kShoulderL: return P::kUpperArmL;
    case P::kShoulderR: return P::kUpperArmR;
    default: return P::kNone;
  }
}

bool descends(const Skeleton& sk, int j, int ancestor) {
  for (int k = sk.parents[j]; k >= 0; k = sk.parents[k])
    if (k == ancestor) return true;
  return false;
}

// The nearest descendant of j with part p (skipping a missing spine or
// shoulder), -1 when none.
int joint_below(const Skeleton& sk, const std::vector<P>& parts, int j, P p) {
  for (P want = p; want != P::kNone; want = skip_to(want))
    for (int k = j + 1; k < sk.num_joints(); ++k)
      if (parts[k] == want && descends(sk, k, j)) return k;
  return -1;
}

// World directions of the standing pose's bones, left side (right: x negated).
Vec3 aim_of(P p) {
  switch (left_of(p)) {
    case P::kShoulderL: return {1.0f, 0.0f, 0.0f};
    case P::kUpperArmL: return glm::normalize(Vec3(1.0f, -1.1f, 0.0f));
    case P::kLowerArmL:
    case P::kHandL: return glm::normalize(Vec3(1.0f, -1.1f, 0.15f));
    case P::kUpperLegL: return glm::normalize(Vec3(0.06f, -1.0f, 0.0f));
    case P::kLowerLegL: return {0.0f, -1.0f, 0.0f};
    case P::kFootL: return glm::normalize(Vec3(0.0f, -0.45f, 1.0f));
    case P::kToesL: return {0.0f, 0.0f, 1.0f};
    default: return {0.0f, 1.0f, 0.0f};  // hips, spine, chest, neck, head
  }
}

Vec3 sided(P p, Vec3 v) {
  if (p >= P::kShoulderR) v.x = -v.x;
  return v;
}

// A tapered capsule from a to b, radii ra to rb; `flat` squeezes the
// torso front to back; `owners` the joints along it (for the weights).
struct Piece {
  Vec3 a, b;
  float ra, rb, flat = 1.0f;
  int joint_a = -1, joint_b = -1;  // the joints it joins (b: -1 for an end piece)
  std::vector<int> chain;          // joints from a towards b, each owning its stretch
  std::vector<Vec3> chain_at;      // their bind positions, then b
};

float piece_distance(const Piece& s, const Vec3& p, float* t_out = nullptr) {
  const Vec3 ab = s.b - s.a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - s.a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  Vec3 d = p - (s.a + t * ab);
  d.z /= s.flat;
  if (t_out) *t_out = t;
  return glm::length(d) - (s.ra + t * (s.rb - s.ra));
}

float smooth_min(float a, float b, float k) {
  const float h = std::max(k - std::fabs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}

float segment_distance(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

}  // namespace

std::vector<Quat> standing_pose(const Skeleton& sk) {
  const int J = sk.num_joints();
  const std::vector<P> parts = body_parts(sk, nullptr);
  std::vector<Quat> local(J, Quat(1, 0, 0, 0)), global(J);
  for (int j = 0; j < J; ++j) {
    const int parent = sk.parents[j];
    const Quat up = parent >= 0 ? global[parent] : Quat(1, 0, 0, 0);
    global[j] = up;
    const std::vector<P> next = next_parts(parts[j]);
    int aim = next.empty() ? -1 : joint_below(sk, parts, j, next[0]);
    Vec3 bone(0.0f);
    if (aim >= 0) {
      // The aimed joint's offset in j's frame, through any joints between.
      Vec3 at = sk.offsets[aim];
      for (int k = sk.parents[aim]; k != j; k = sk.parents[k]) at += sk.offsets[k];
      bone = at;
    } else if (parts[j] != P::kNone && sk.has_end_site[j]) {
      bone = sk.end_sites[j];
    }
    if (parts[j] == P::kNone || glm::length(bone) < 1e-3f) continue;
    global[j] = glm::normalize(shortest_arc(up * bone, sided(parts[j], aim_of(parts[j]))) * up);
    // Hips and chest: also turn about the spine so that left is +X.
    const P side_l = parts[j] == P::kHips ? P::kUpperLegL : parts[j] == P::kChest ? P::kShoulderL : P::kNone;
    if (side_l != P::kNone) {
      const int l = joint_below(sk, parts, j, side_l), r = joint_below(sk, parts, j, mirror(side_l));
      if (l >= 0 && r >= 0) {
        auto offset_from_j = [&](int k) {
          Vec3 at(0.0f);
          for (; k != j; k = sk.parents[k]) at += sk.offsets[k];  // along the chain, rest frames
          return at;
        };
        const Vec3 axis = aim_of(parts[j]);
        Vec3 across = global[j] * (offset_from_j(l) - offset_from_j(r));
        across -= axis * glm::dot(across, axis);
        if (glm::length(across) > 1e-3f) global[j] = glm::normalize(shortest_arc(across, Vec3(1, 0, 0)) * global[j]);
      }
    }
    local[j] = glm::normalize(glm::inverse(up) * global[j]);
  }
  return local;
}

bool make_mannequin(const Skeleton& sk, Character* out, std::string* error) {
  std::string why;
  if (!sk.valid(&why)) return *error = "the skeleton is not valid: " + why, false;
  const int J = sk.num_joints();
  const std::vector<P> parts = body_parts(sk, nullptr);
  std::vector<std::string> missing;
  for (P need : {P::kHips, P::kUpperLegL, P::kLowerLegL, P::kFootL, P::kUpperLegR, P::kLowerLegR, P::kFootR,
                 P::kUpperArmL, P::kLowerArmL, P::kUpperArmR, P::kLowerArmR})
    if (std::find(parts.begin(), parts.end(), need) == parts.end()) missing.push_back(body_part_name(need));
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    *error = "no mannequin for this skeleton: no joint is its " + list;
    return false;
  }

  Character c;
  c.name = "Mannequin";
  c.skeleton = sk;
  const std::vector<Quat> pose = standing_pose(sk);
  c.bind_positions.resize(J);
  c.bind_rotations.resize(J);
  forward_kinematics(sk, pose.data(), Vec3(0.0f), c.bind_positions.data(), c.bind_rotations.data());
  // Stand the feet on the ground.
  float lowest = 1e30f;
  for (const Vec3& p : c.bind_positions) lowest = std::min(lowest, p.y);
  const float s = std::max(leg_length(sk), 1.0f) / 85.0f;  // radii are for a body of 85 cm legs
  for (Vec3& p : c.bind_positions) p.y -= lowest - 3.0f * s;
  const std::vector<Vec3>& b = c.bind_positions;

  // The pieces: one per bone between body parts, radii in cm for 85 cm
  // legs (start, end, front-to-back squeeze), then the ends (head, hands,
  // heels, toes).
  std::vector<Piece> pieces;
  auto chain_of = [&](int from, int to) {
    std::vector<int> chain;
    for (int k = sk.parents[to]; k != from; k = sk.parents[k]) chain.insert(chain.begin(), k);
    chain.insert(chain.begin(), from);
    return chain;
  };
  auto add = [&](int ja, int jb, Vec3 a, Vec3 e, float ra, float rb, float flat) {
    Piece p;
    p.a = a, p.b = e, p.ra = ra * s, p.rb = rb * s, p.flat = flat, p.joint_a = ja, p.joint_b = jb;
    p.chain = jb >= 0 ? chain_of(ja, jb) : std::vector<int>{ja};
    for (int k : p.chain) p.chain_at.push_back(b[k]);
    p.chain_at.push_back(e);
    p.chain_at.front() = a;
    pieces.push_back(p);
  };
  for (int j = 0; j < J; ++j) {
    for (P next : next_parts(parts[j])) {
      const int k = joint_below(sk, parts, j, next);
      if (k < 0) continue;
      float ra = 4, rb = 4, flat = 1;
      switch (left_of(parts[j])) {
        case P::kHips:
          if (next == P::kSpine || next == P::kChest) ra = 12.0f, rb = 11.5f, flat = 0.75f;
          else ra = 8.5f, rb = 8.5f, flat = 0.9f;
          break;
        case P::kSpine: ra = 11.5f, rb = 12.5f, flat = 0.72f; break;
        case P::kChest:
          if (next == P::kNeck) ra = 12.5f, rb = 5.5f, flat = 0.72f;
          else ra = 7.0f, rb = 6.0f;
          break;
        case P::kNeck: ra = 5.0f, rb = 5.0f; break;
        case P::kShoulderL: ra = 6.0f, rb = 5.5f; break;
        case P::kUpperArmL: ra = 5.0f, rb = 3.9f; break;
        case P::kLowerArmL: ra = 3.8f, rb = 2.8f; break;
        case P::kUpperLegL: ra = 8.2f, rb = 5.2f; break;
        case P::kLowerLegL: ra = 5.3f, rb = 3.8f; break;
        case P::kFootL: ra = 4.0f, rb = 3.2f; break;
        default: break;
      }
      add(j, k, b[j], b[k], ra, rb, flat);
    }
    const Vec3 up(0, 1, 0), fwd(0, 0, 1);
    switch (left_of(parts[j])) {
      case P::kHead: add(j, -1, b[j] + s * Vec3(0, 6, 1), b[j] + s * Vec3(0, 14, 0), 8.5f, 8.8f, 1.0f); break;
      case P::kHandL: {
        const int parent = sk.parents[j];
        const Vec3 along = parent >= 0 ? glm::normalize(b[j] - b[parent]) : up;
        add(j, -1, b[j] + along * (2.0f * s), b[j] + along * (9.0f * s), 3.2f, 2.6f, 1.0f);
        break;
      }
      case P::kFootL: add(j, -1, b[j], b[j] + s * Vec3(0, -2.5f, -3.5f), 4.0f, 3.6f, 1.0f); break;
      case P::kToesL: add(j, -1, b[j], b[j] + fwd * (6.0f * s), 3.2f, 2.6f, 1.0f); break;
      default: break;
    }
  }

  // Pieces meeting at a joint blend, and so do a piece and the pieces of
  // its start joint's parent (the shoulder into the chest, the thigh into
  // the pelvis: no crease there); the rest only touch (the arm and the
  // chest, the two thighs).
  const size_t n = pieces.size();
  std::vector<std::vector<size_t>> blend(n);
  auto next_to = [&](const Piece& x, const Piece& y) {
    return x.joint_a == y.joint_a || x.joint_b == y.joint_a || sk.parents[y.joint_a] == x.joint_a;
  };
  for (size_t i = 0; i < n; ++i)
    for (size_t k = i + 1; k < n; ++k)
      if (next_to(pieces[i], pieces[k]) || next_to(pieces[k], pieces[i])) blend[i].push_back(k);
  const float k_blend = 3.5f * s;
  std::vector<float> d(n);
  auto field = [&](const Vec3& p) {
    for (size_t i = 0; i < n; ++i) d[i] = piece_distance(pieces[i], p);
    float best = 1e30f;
    for (size_t i = 0; i < n; ++i) {
      best = std::min(best, d[i]);
      for (size_t k : blend[i]) best = std::min(best, smooth_min(d[i], d[k], k_blend));
    }
    return best;
  };
  Vec3 lo(1e30f), hi(-1e30f);
  for (const Piece& p : pieces) {
    const float r = std::max(p.ra, p.rb) + 3.0f * s;
    lo = glm::min(lo, glm::min(p.a, p.b) - Vec3(r));
    hi = glm::max(hi, glm::max(p.a, p.b) + Vec3(r));
  }
  const TriangleMesh surface = surface_nets(field, lo, hi, 1.8f * s);

  // Weights from the pieces the vertex lies on: the nearest surface's piece
  // and the pieces blended with it (so a thigh never follows the other
  // leg), each by how near its surface is; a piece's share goes to the
  // joint owning the stretch of bone nearest the vertex.
  const float sigma = 2.5f * s;
  SkinnedMesh& m = c.mesh;
  m.positions = surface.positions;
  m.normals = surface.normals;
  m.indices = surface.indices;
  m.joints.resize(m.positions.size());
  m.weights.resize(m.positions.size());
  std::vector<float> joint_w(J);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const Vec3& x = m.positions[v];
    size_t nearest = 0;
    for (size_t i = 0; i < n; ++i) {
      d[i] = piece_distance(pieces[i], x);
      if (d[i] < d[nearest]) nearest = i;
    }
    std::fill(joint_w.begin(), joint_w.end(), 0.0f);
    auto share = [&](size_t i) {
      const Piece& p = pieces[i];
      size_t best = 0;
      for (size_t k = 0; k + 1 < p.chain_at.size(); ++k)
        if (segment_distance(p.chain_at[k], p.chain_at[k + 1], x) <
            segment_distance(p.chain_at[best], p.chain_at[best + 1], x))
          best = k;
      const float z = (d[i] - d[nearest]) / sigma;
      joint_w[p.chain[best]] = std::max(joint_w[p.chain[best]], std::exp(-z * z));
    };
    share(nearest);
    for (size_t i = 0; i < n; ++i) {
      const bool joined = std::find(blend[nearest].begin(), blend[nearest].end(), i) != blend[nearest].end() ||
                          std::find(blend[i].begin(), blend[i].end(), nearest) != blend[i].end();
      if (joined) share(i);
    }
    std::array<int, 4> top{-1, -1, -1, -1};
    for (int jt = 0; jt < J; ++jt) {
      if (joint_w[jt] <= 0.01f) continue;
      for (int slot = 0; slot < 4; ++slot) {
        if (top[slot] < 0 || joint_w[jt] > joint_w[top[slot]]) {
          for (int q = 3; q > slot; --q) top[q] = top[q - 1];
          top[slot] = jt;
          break;
        }
      }
    }
    float sum = 0.0f;
    for (int q = 0; q < 4; ++q) sum += top[q] >= 0 ? joint_w[top[q]] : 0.0f;
    for (int q = 0; q < 4; ++q) {
      m.joints[v][q] = static_cast<uint16_t>(top[q] >= 0 ? top[q] : 0);
      m.weights[v][q] = top[q] >= 0 ? joint_w[top[q]] / sum : 0.0f;
    }
  }
  if (!c.valid(&why)) return *error = "the mannequin came out wrong: " + why, false;
  *out = std::move(c);
  return true;
}

}  // namespace mofa

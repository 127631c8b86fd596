#include "retarget/topology.h"

#include <algorithm>
#include <cmath>

namespace mofa {
namespace {

// Each joint's children and its longest path of bones down (bone lengths,
// the same in every pose).
struct Tree {
  std::vector<std::vector<int>> children;
  std::vector<float> reach;  // cm below the joint along its longest path
  std::vector<int> longest;  // the child that path goes through, -1 at a leaf
};

Tree tree_of(const Skeleton& sk) {
  const int n = sk.num_joints();
  Tree t;
  t.children.resize(n);
  t.reach.assign(n, 0.0f);
  t.longest.assign(n, -1);
  for (int j = 1; j < n; ++j)
    if (sk.parents[j] >= 0) t.children[sk.parents[j]].push_back(j);
  for (int j = n - 1; j >= 0; --j)  // children come after their parent
    for (int c : t.children[j]) {
      const float r = glm::length(sk.offsets[c]) + t.reach[c];
      if (t.longest[j] < 0 || r > t.reach[j]) t.reach[j] = r, t.longest[j] = c;
    }
  return t;
}

std::vector<int> chain_from(const Tree& t, int j) {
  std::vector<int> c;
  for (; j >= 0; j = t.longest[j]) c.push_back(j);
  return c;
}

float extent(const Skeleton& sk, const Tree& t, int c) { return glm::length(sk.offsets[c]) + t.reach[c]; }

// The two longest branches of j with a limb's three joints (upper, lower,
// end), longest first, `except` aside; fewer when j has fewer.
std::vector<int> limb_branches(const Skeleton& sk, const Tree& t, int j, int except) {
  std::vector<int> b;
  for (int c : t.children[j])
    if (c != except && chain_from(t, c).size() >= 3) b.push_back(c);
  std::sort(b.begin(), b.end(), [&](int x, int y) { return extent(sk, t, x) > extent(sk, t, y); });
  if (b.size() > 2) b.resize(2);
  return b;
}

// Below s (s included), the joint that looks most like a chest: three
// branches or more, two of them limbs, the shorter limb as long as can be
// (arms, not a foot's toes or a hand's fingers). *arm: that limb's length.
int chest_below(const Skeleton& sk, const Tree& t, int s, float* arm) {
  int best = -1;
  *arm = 0.0f;
  for (int k = s; k < sk.num_joints(); ++k) {
    int a = k;
    while (a >= 0 && a != s) a = sk.parents[a];
    if (a != s || t.children[k].size() < 3) continue;
    const std::vector<int> limbs = limb_branches(sk, t, k, -1);
    if (limbs.size() < 2) continue;
    const float shorter = extent(sk, t, limbs[1]);
    if (shorter > *arm) best = k, *arm = shorter;
  }
  return best;
}

struct Body {
  int hips = -1, chest = -1, neck = -1, head = -1;
  std::vector<int> legs, arms;  // each limb's first joint below the hips or chest
};

// The body with hips at h: the spine is the branch whose chest has the
// longest arms, the legs the two longest other limbs.
bool body_at(const Skeleton& sk, const Tree& t, int h, Body* b) {
  if (t.children[h].size() < 3) return false;
  int spine = -1;
  float best_arm = 0.0f;
  for (int c : t.children[h]) {
    float arm = 0.0f;
    const int chest = chest_below(sk, t, c, &arm);
    if (chest >= 0 && arm > best_arm) spine = c, b->chest = chest, best_arm = arm;
  }
  if (spine < 0) return false;
  b->legs = limb_branches(sk, t, h, spine);
  if (b->legs.size() < 2) return false;
  b->hips = h;
  b->arms = limb_branches(sk, t, b->chest, -1);
  return true;
}

// Where the upper limb starts in a limb's chain: at its two longest
// adjacent bones (a clavicle or hip bone above them, a foot or hand below).
size_t upper_limb(const Skeleton& sk, const std::vector<int>& chain) {
  size_t best = 0;
  float best_len = -1.0f;
  for (size_t i = 0; i + 2 < chain.size(); ++i) {
    const float len = glm::length(sk.offsets[chain[i + 1]]) + glm::length(sk.offsets[chain[i + 2]]);
    if (len > best_len) best = i, best_len = len;
  }
  return best;
}

Vec3 unit_or_zero(const Vec3& v) {
  const float l = glm::length(v);
  return l > 1e-6f ? v / l : Vec3(0.0f);
}

}  // namespace

bool parts_from_topology(const Skeleton& sk, const std::vector<Vec3>& p, std::vector<BodyPart>* parts,
                         std::vector<std::string>* notes) {
  const Tree t = tree_of(sk);
  const int n = sk.num_joints();
  Body b;
  const auto named_hips = std::find(parts->begin(), parts->end(), BodyPart::kHips);
  if (named_hips == parts->end() || !body_at(sk, t, static_cast<int>(named_hips - parts->begin()), &b)) {
    b = Body{};
    for (int h = 0; h < n && !body_at(sk, t, h, &b); ++h) b = Body{};
  }
  if (b.hips < 0) return true;  // no body: the caller refuses what it needs
  // The neck: of the chest's other branches, the one pointing most up.
  const Vec3 up = unit_or_zero(p[b.chest] - p[b.hips]);
  float most_up = -2.0f;
  for (int c : t.children[b.chest]) {
    if (std::find(b.arms.begin(), b.arms.end(), c) != b.arms.end()) continue;
    const float u = glm::dot(unit_or_zero(p[c] - p[b.chest]), up);
    if (u > most_up) b.neck = c, most_up = u;
  }
  if (b.neck >= 0) b.head = t.longest[b.neck];

  std::vector<std::vector<int>> legs, arms;
  for (int c : b.legs) legs.push_back(chain_from(t, c));
  for (int c : b.arms) arms.push_back(chain_from(t, c));
  // Left is up x forward, forward the way the toes point.
  Vec3 forward(0.0f);
  float feet = 0.0f;
  for (const std::vector<int>& leg : legs) {
    const size_t u = upper_limb(sk, leg);
    if (u + 3 >= leg.size()) continue;
    const Vec3 d = p[leg[u + 3]] - p[leg[u + 2]];
    forward += d - glm::dot(d, up) * up, feet += glm::length(d);
  }
  std::string facing;
  if (!(feet > 0.0f && glm::length(forward) > 0.25f * feet)) {
    forward = Vec3(0, 0, 1) - up.z * up;
    facing = " (no toes to face by: taken to face +Z)";
  }
  const Vec3 left = unit_or_zero(glm::cross(up, unit_or_zero(forward)));
  bool sides_known = glm::length(left) > 0.5f;
  // Sort a pair of limbs left first, by their upper joints' sides.
  auto left_first = [&](std::vector<std::vector<int>>* limbs) {
    if (limbs->size() < 2) return;
    const Vec3 d = p[(*limbs)[0][upper_limb(sk, (*limbs)[0])]] - p[(*limbs)[1][upper_limb(sk, (*limbs)[1])]];
    const float s = glm::dot(d, left);
    sides_known &= std::fabs(s) > 0.25f * glm::length(d) && glm::length(d) > 1e-4f;
    if (s < 0.0f) std::swap((*limbs)[0], (*limbs)[1]);
  };
  left_first(&legs);
  left_first(&arms);

  std::string found;
  bool sided_claims = false;  // whether the sides matter for what was claimed
  auto claim = [&](int j, BodyPart part) {
    if (j < 0 || (*parts)[j] != BodyPart::kNone ||
        std::find(parts->begin(), parts->end(), part) != parts->end())
      return;
    (*parts)[j] = part;
    sided_claims |= part >= BodyPart::kShoulderL;
    found += (found.empty() ? "" : ", ") + std::string(body_part_name(part)) + " '" + sk.names[j] + "'";
  };
  claim(b.hips, BodyPart::kHips);
  claim(b.neck, BodyPart::kNeck);
  claim(b.head, BodyPart::kHead);
  const int shift = static_cast<int>(BodyPart::kShoulderR) - static_cast<int>(BodyPart::kShoulderL);
  auto sided = [&](BodyPart left_part, size_t side) {
    return static_cast<BodyPart>(static_cast<int>(left_part) + static_cast<int>(side) * shift);
  };
  for (size_t s = 0; s < legs.size(); ++s) {
    const std::vector<int>& leg = legs[s];
    const size_t u = upper_limb(sk, leg);
    claim(leg[u], sided(BodyPart::kUpperLegL, s));
    claim(leg[u + 1], sided(BodyPart::kLowerLegL, s));
    claim(leg[u + 2], sided(BodyPart::kFootL, s));
    if (u + 3 < leg.size()) claim(leg[u + 3], sided(BodyPart::kToesL, s));
  }
  for (size_t s = 0; s < arms.size(); ++s) {
    const std::vector<int>& arm = arms[s];
    const size_t u = upper_limb(sk, arm);
    if (u > 0) claim(arm[u - 1], sided(BodyPart::kShoulderL, s));
    claim(arm[u], sided(BodyPart::kUpperArmL, s));
    claim(arm[u + 1], sided(BodyPart::kLowerArmL, s));
    claim(arm[u + 2], sided(BodyPart::kHandL, s));
  }
  if (!sided_claims) facing.clear(), sides_known = true;
  if (!found.empty() && notes) {
    notes->push_back("found by the hierarchy (names of no known scheme): " + found + facing +
                     (sides_known ? "" : "; its pose does not tell left from right, so the sides are guessed"));
  }
  return sides_known;
}

}  // namespace mofa

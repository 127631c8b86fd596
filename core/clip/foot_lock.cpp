#include "clip/foot_lock.h"

#include <algorithm>
#include <cmath>

namespace mofa {
namespace {

// The first joint of a side's foot joints whose parent and grandparent exist.
int ankle_of(const Skeleton& sk, const std::vector<int>& joints) {
  for (int j : joints) {
    const int knee = sk.parents[j];
    if (knee > 0 && sk.parents[knee] >= 0) return j;
  }
  return -1;
}

// Moves frame f's ankle onto target by IK on its leg, keeping the foot's
// global orientation.
void reach(const Skeleton& sk, int ankle, const Vec3& target, Quat* local, const Vec3& root) {
  const int n = sk.num_joints();
  const int knee = sk.parents[ankle], hip = sk.parents[knee];
  std::vector<Vec3> p(n);
  std::vector<Quat> g(n);
  forward_kinematics(sk, local, root, p.data(), g.data());
  const Quat foot_global = g[ankle];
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

}  // namespace

bool lock_feet(const Clip& clip, const FootContacts& contacts, Clip* out, std::string* error,
               const std::vector<int>& pinned) {
  const Skeleton& sk = clip.skeleton;
  if (contacts.num_frames != clip.num_frames) return *error = "the contacts are of another clip", false;
  Clip c = clip;
  const int n = sk.num_joints();
  for (int side = 0; side < 2; ++side) {
    const int ankle = ankle_of(sk, side == 0 ? contacts.left_joints : contacts.right_joints);
    if (ankle < 0) return *error = "no leg (ankle, knee, hip) above the feet", false;
    const std::vector<unsigned char>& on = side == 0 ? contacts.left : contacts.right;
    for (int a = 0; a < c.num_frames;) {
      if (!on[a]) {
        ++a;
        continue;
      }
      int b = a;
      while (b + 1 < c.num_frames && on[b + 1]) ++b;
      if (b > a) {
        // The stance stands where it begins, or where its first pinned frame has the ankle.
        int anchor = -1;
        for (int k : pinned) {
          if (k >= a && k <= b && (anchor < 0 || k < anchor)) anchor = k;
        }
        if (anchor < 0) anchor = a;
        std::vector<Vec3> p(n);
        forward_kinematics(sk, c.frame_rotations(anchor), c.root_positions[anchor], p.data(), nullptr);
        const Vec3 target = p[ankle];
        for (int f = a; f <= b; ++f) {
          if (f == anchor || std::find(pinned.begin(), pinned.end(), f) != pinned.end()) continue;
          reach(sk, ankle, target, c.frame_rotations(f), c.root_positions[f]);
        }
      }
      a = b + 1;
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
                         std::string* error, const std::vector<int>& pinned) {
  FootContacts contacts;
  return generated_contacts(clip, contact_prob, &contacts, error) &&
         lock_feet(clip, contacts, out, error, pinned);
}

}  // namespace mofa

#include "clip/foot_lock.h"

#include <algorithm>
#include <cmath>

namespace mofa {
namespace {

constexpr int kEaseFrames = 6;  // a lock's offset fades over this many frames where no stance follows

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
  const int n = sk.num_joints(), frames = c.num_frames;
  std::vector<char> is_pinned(frames, 0);
  for (int k : pinned)
    if (k >= 0 && k < frames) is_pinned[k] = 1;
  std::vector<Vec3> p(n);
  for (int side = 0; side < 2; ++side) {
    const int ankle = ankle_of(sk, side == 0 ? contacts.left_joints : contacts.right_joints);
    if (ankle < 0) return *error = "no leg (ankle, knee, hip) above the feet", false;
    const std::vector<unsigned char>& on = side == 0 ? contacts.left : contacts.right;
    std::vector<Vec3> ankle_at(frames);  // the ankle as the clip has it
    for (int f = 0; f < frames; ++f) {
      forward_kinematics(sk, c.frame_rotations(f), c.root_positions[f], p.data(), nullptr);
      ankle_at[f] = p[ankle];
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
      if (b > a) {
        // The stance stands where it begins, or where its first pinned frame has the ankle.
        int anchor = a;
        for (int f = a; f <= b; ++f) {
          if (is_pinned[f]) {
            anchor = f;
            break;
          }
        }
        for (int f = a; f <= b; ++f) {
          offset[f] = is_pinned[f] ? Vec3(0.0f) : ankle_at[anchor] - ankle_at[f];
          fixed[f] = 1;
        }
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
    for (int f = 0; f < frames; ++f) {
      if (is_pinned[f] || glm::length(offset[f]) < 1e-4f) continue;
      reach(sk, ankle, ankle_at[f] + offset[f], c.frame_rotations(f), c.root_positions[f]);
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

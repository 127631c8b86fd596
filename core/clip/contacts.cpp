#include "clip/contacts.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "skeleton/symmetry.h"

namespace mofa {
namespace {

bool is_foot_name(std::string name) {
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : {"foot", "toe", "ankle", "heel"}) {
    if (name.find(word) != std::string::npos) return true;
  }
  return false;
}

// find_foot_joints with the skeleton's symmetry already found.
bool feet_of(const Skeleton& sk, const Symmetry& sym, std::vector<int>* left, std::vector<int>* right,
             std::string* error) {
  left->clear();
  right->clear();
  for (int j = 0; j < sk.num_joints(); ++j) {
    if (sym.side[j] == Side::kCentre || !is_foot_name(sk.names[j])) continue;
    (sym.side[j] == Side::kLeft ? left : right)->push_back(j);
  }
  if (left->empty() || right->empty()) {
    if (error) *error = "no left and right foot joints (names with foot/toe/ankle/heel and a side)";
    return false;
  }
  return true;
}

}  // namespace

bool find_foot_joints(const Skeleton& sk, std::vector<int>* left, std::vector<int>* right,
                      std::string* error) {
  Symmetry sym;
  return find_symmetry(sk, &sym, error) && feet_of(sk, sym, left, right, error);
}

std::vector<int> contact_channel_joints(const Skeleton& sk) {
  std::vector<int> left, right;
  if (!find_foot_joints(sk, &left, &right, nullptr)) return {};
  left.insert(left.end(), right.begin(), right.end());
  return left;
}

bool foot_contacts(const Clip& clip, const ContactParams& params, FootContacts* out, std::string* error) {
  const Skeleton& sk = clip.skeleton;
  const int joints = sk.num_joints();
  Symmetry sym;
  if (!find_symmetry(sk, &sym, error)) return false;
  FootContacts fc;
  if (!feet_of(sk, sym, &fc.left_joints, &fc.right_joints, error)) return false;
  const int frames = std::max(clip.num_frames, 0);
  fc.num_frames = frames;
  fc.left.assign(frames, 0);
  fc.right.assign(frames, 0);
  fc.joint_contact.assign(static_cast<size_t>(frames) * joints, 0);
  fc.floor_cm.assign(joints, 0.0f);
  if (frames == 0) {
    *out = std::move(fc);
    return true;
  }
  const std::vector<Vec3> p = clip_joint_positions(clip);
  auto at = [&](int f, int j) -> const Vec3& { return p[static_cast<size_t>(f) * joints + j]; };
  auto horizontal = [](const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); };

  std::vector<int> feet = fc.left_joints;
  feet.insert(feet.end(), fc.right_joints.begin(), fc.right_joints.end());
  for (int j : feet) {
    float floor = at(0, j).y;
    for (int f = 0; f < frames; ++f) floor = std::min({floor, at(f, j).y, at(f, sym.partner[j]).y});
    fc.floor_cm[j] = floor;
    for (int f = 0; f < frames; ++f) {
      float speed = 0.0f;
      if (frames > 1) {
        const float back = f > 0 ? horizontal(at(f, j), at(f - 1, j)) : INFINITY;
        const float fwd = f + 1 < frames ? horizontal(at(f + 1, j), at(f, j)) : INFINITY;
        speed = std::min(back, fwd) * clip.fps;
      }
      const bool contact = at(f, j).y - floor < params.height_cm && speed < params.speed_cm_s;
      fc.joint_contact[static_cast<size_t>(f) * joints + j] = contact ? 1 : 0;
      if (contact) (sym.side[j] == Side::kLeft ? fc.left : fc.right)[f] = 1;
    }
  }
  *out = std::move(fc);
  return true;
}

bool contacts_from_probabilities(const Clip& clip, const std::vector<float>& prob, const ContactHysteresis& h,
                                 FootContacts* out, std::string* error) {
  FootContacts fc;
  if (!foot_contacts(clip, ContactParams{}, &fc, error)) return false;  // joints and floors
  std::vector<int> feet = fc.left_joints;
  feet.insert(feet.end(), fc.right_joints.begin(), fc.right_joints.end());
  const int F = static_cast<int>(feet.size()), frames = fc.num_frames, J = clip.num_joints();
  if (prob.size() != static_cast<size_t>(frames) * F) {
    if (error) {
      *error = "contact probabilities: " + std::to_string(prob.size()) + " values for " +
               std::to_string(frames) + " frames of " + std::to_string(F) + " foot joints";
    }
    return false;
  }
  std::fill(fc.joint_contact.begin(), fc.joint_contact.end(), 0);
  std::fill(fc.left.begin(), fc.left.end(), 0);
  std::fill(fc.right.begin(), fc.right.end(), 0);
  std::vector<unsigned char> on(frames);
  // Runs of `value` shorter than min_frames flip to the other value; a run
  // touching either end of the clip may continue outside it and is kept.
  auto drop_short = [&](unsigned char value) {
    for (int f = 0; f < frames;) {
      int e = f;
      while (e < frames && on[e] == on[f]) ++e;
      if (on[f] == value && f > 0 && e < frames && e - f < h.min_frames)
        std::fill(&on[f], &on[0] + e, 1 - value);
      f = e;
    }
  };
  for (int i = 0; i < F; ++i) {
    bool in = false;
    for (int f = 0; f < frames; ++f) {
      const float p = prob[static_cast<size_t>(f) * F + i];
      in = in ? p >= h.off : p > h.on;
      on[f] = in ? 1 : 0;
    }
    drop_short(0);  // a one-frame lift inside a stance is noise
    drop_short(1);  // so is a one-frame touch in the air
    const int j = feet[i];
    const bool left = i < static_cast<int>(fc.left_joints.size());
    for (int f = 0; f < frames; ++f) {
      if (!on[f]) continue;
      fc.joint_contact[static_cast<size_t>(f) * J + j] = 1;
      (left ? fc.left : fc.right)[f] = 1;
    }
  }
  *out = std::move(fc);
  return true;
}

}  // namespace mofa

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

}  // namespace

bool foot_contacts(const Clip& clip, const ContactParams& params, FootContacts* out, std::string* error) {
  const Skeleton& sk = clip.skeleton;
  const int joints = sk.num_joints();
  Symmetry sym;
  if (!find_symmetry(sk, &sym, error)) return false;
  FootContacts fc;
  for (int j = 0; j < joints; ++j) {
    if (sym.side[j] == Side::kCentre || !is_foot_name(sk.names[j])) continue;
    (sym.side[j] == Side::kLeft ? fc.left_joints : fc.right_joints).push_back(j);
  }
  if (fc.left_joints.empty() || fc.right_joints.empty()) {
    if (error) *error = "no left and right foot joints (names with foot/toe/ankle/heel and a side)";
    return false;
  }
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

}  // namespace mofa

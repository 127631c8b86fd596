// Foot contacts: per frame, is each foot on the ground?
//
// Foot joints are found by name: a joint with a side (symmetry.h) whose name
// contains "foot", "toe", "ankle" or "heel" (any case). A foot joint is in
// contact at a frame when
//   height < height_cm  and  horizontal speed < speed_cm_s,
// where height is measured from the floor of that kind of joint: the lowest
// the joint or its partner gets in the clip (ankles stand higher than toes,
// and a foot lifted all clip long still gets the other foot's floor), and
// the speed is the smaller of the backward and forward differences (a foot
// that just landed or is about to lift is still standing at that frame). A
// foot is in contact when any of its joints is. Assumes flat ground that the
// feet touch at least once.
#pragma once

#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa {

struct ContactParams {
  float height_cm = 5.0f;    // above the joint's floor
  float speed_cm_s = 30.0f;  // horizontal (x/z)
};

struct FootContacts {
  int num_frames = 0;
  std::vector<int> left_joints, right_joints;  // foot joints of each side
  std::vector<unsigned char> left, right;      // [frame] 1 = in contact
  std::vector<unsigned char> joint_contact;    // [frame * J + joint], 0 off the feet
  std::vector<float> floor_cm;  // [joint]: the height a foot joint's is measured from, 0 off the feet
};

// False with *error when the skeleton has no left and right foot joints.
bool foot_contacts(const Clip& clip, const ContactParams& params, FootContacts* out, std::string* error);

}  // namespace mofa

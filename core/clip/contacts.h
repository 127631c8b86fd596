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

// The foot joints by the rule above, each side in joint order.
bool find_foot_joints(const Skeleton& skeleton, std::vector<int>* left, std::vector<int>* right,
                      std::string* error);
// The model's contact channels: the foot joints, left then right
// (model_config.h contact_joints); empty for a rig without feet.
std::vector<int> contact_channel_joints(const Skeleton& skeleton);

// Contacts from per-frame probabilities of the foot joints, as the model
// predicts them: a joint enters contact above `on` and leaves below `off`
// (so a probability wavering near one threshold does not flicker), and a
// contact or a gap shorter than min_frames is dropped (a foot cannot plant
// for one frame, nor lift for one). floor_cm as foot_contacts measures it.
struct ContactHysteresis {
  float on = 0.6f, off = 0.4f;
  int min_frames = 3;
};
// prob: clip.num_frames x F, F = left.size() + right.size() of
// find_foot_joints. False with *error for a rig without feet or another F.
bool contacts_from_probabilities(const Clip& clip, const std::vector<float>& prob, const ContactHysteresis& h,
                                 FootContacts* out, std::string* error);

}  // namespace mofa

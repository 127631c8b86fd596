// Foot-skate cleanup: while a foot is in contact (clip/contacts.h) its ankle
// is held where the contact began, and the hip-knee-ankle chain reaches it by
// two-bone IK (the knee bends in its own plane, or towards the toes where
// the leg is nearly straight, then the hip turns the chain onto the
// target; the leg straightens softly over its last 2 cm, so a held ankle
// at the edge of reach may come up to 0.74 cm short). The foot keeps its
// global orientation; nothing else moves but the pelvis's height (below).
// Contacts shorter than two frames are left alone. Pinned frames (keys) keep their pose: a stance that
// contains one stands where that frame has the ankle, instead of where the
// stance began. Between stances
// the ankle's offset eases (smoothstep) from where the last one held it to
// where the next one will, and fades out over a few frames at the clip's
// ends and into pinned frames, so a lock never pops when it lets go. Where
// the body has walked on so far that the leg cannot reach the held ankle,
// the foot rolls on its planted toes (the heel lifts, as a captured foot's
// does at toe-off) until even that, with the pelvis up to 5 cm lower, does
// not reach (not at rest, nor walking backwards); then it steps: lifted in
// an arc over 6 frames, it lands a little ahead of where the body is going
// and stands there. Where the
// model keeps both feet in contact while the body moves on (strafing,
// backwards: a shuffle), the feet take these steps in turn, one standing
// while the other steps, instead of both sliding at once. Where a foot has
// to step while the model still has the other in the air for a while (its
// swing slower than its body: strafing, backwards, tight turns), that swing
// is cut short and lands first, so that one foot stands. Where a foot does
// not roll (backwards, sideways, at rest) a stance is held as far as the
// pelvis sinking by up to 10 cm (easing, never on a pinned frame) lets the
// leg reach: the model walks those on nearly straight legs.
#pragma once

#include <string>
#include <vector>

#include "clip/clip.h"
#include "clip/contacts.h"

namespace mofa {

// Frames [first, last], both included.
struct FrameSpan {
  int first = 0, last = -1;
};
constexpr float kDownCm = 3.0f;

// Within `rests` (where the body stands still) a foot stays down from the
// first frame it is in contact or within kDownCm of its floor to the rest's
// end, and keeps its orientation there, toes included: the model keeps
// stepping in place and rolling its feet where the path stops. Where the
// clip stands of itself (`standing`: its feet still, model/stand.h), a foot
// held more than 3 cm from where the clip has it steps there first.
// False with *error when the skeleton has no foot whose parent and
// grandparent form a leg (ankle -> knee -> hip), or the contacts are not
// the clip's.
bool lock_feet(const Clip& clip, const FootContacts& contacts, Clip* out, std::string* error,
               const std::vector<int>& pinned = {}, const std::vector<FrameSpan>& rests = {},
               const std::vector<FrameSpan>& standing = {});

// The contacts of a generated clip: the model's (contact_prob, frames x F
// as MotionGenerator::generate returns them, through the hysteresis of
// contacts_from_probabilities) or, when it is empty (a model without a
// contact head), the velocity rule's (foot_contacts).
bool generated_contacts(const Clip& clip, const std::vector<float>& contact_prob, FootContacts* out,
                        std::string* error);
// lock_feet on generated_contacts; then no foot joint more than 2 cm under
// the floor (y = 0, where the model's clips stand), lifted by its leg
// (not on pinned frames): the model can sink one up to 15 cm into it.
bool lock_generated_feet(const Clip& clip, const std::vector<float>& contact_prob, Clip* out,
                         std::string* error, const std::vector<int>& pinned = {},
                         const std::vector<FrameSpan>& rests = {}, const std::vector<FrameSpan>& standing = {});

}  // namespace mofa

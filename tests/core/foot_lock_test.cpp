// Foot-skate cleanup: a body gliding over the ground with its feet "planted"
// gets its ankles held still by leg IK, and its foot sliding falls.
#include "clip/foot_lock.h"

#include <gtest/gtest.h>

#include "clip_fixtures.h"
#include "eval/metrics.h"

using namespace mofa;

namespace {

Clip gliding(int frames, float cm_per_frame) {
  Clip c = test::still_clip(test::world_aligned_skeleton(), frames, 20.0f);
  const Skeleton& sk = c.skeleton;
  for (int f = 0; f < frames; ++f) {
    // Knees bent a little, so the legs can stretch and fold.
    for (const char* leg : {"LeftLeg", "RightLeg"})
      c.frame_rotations(f)[sk.find(leg)] = quat_from_axis_angle(Vec3(1, 0, 0), 0.4f);
    c.root_positions[f] += Vec3(0, -4, cm_per_frame * f);
  }
  return c;
}

// The velocity rule's contacts of c (its joints and floors), then every
// frame of both feet set to `on`.
FootContacts every_frame(const Clip& c, unsigned char on) {
  FootContacts fc;
  std::string error;
  EXPECT_TRUE(foot_contacts(c, ContactParams{}, &fc, &error)) << error;
  std::fill(fc.left.begin(), fc.left.end(), on);
  std::fill(fc.right.begin(), fc.right.end(), on);
  return fc;
}

// How far short of where it is held a held ankle may come where the leg is
// near straight: the IK straightens softly over its last 2 cm
// (foot_lock.cpp kSoftReachCm), reaching 2 / e cm short at full stretch.
constexpr float kHeldCm = 0.75f;

// Frames (from 1) on which at least one ankle moves less than `cm`.
int frames_a_foot_stands(const Positions& p, const Skeleton& sk, float cm) {
  const int ankles[2] = {sk.find("LeftFoot"), sk.find("RightFoot")};
  int n = 0;
  for (int f = 1; f < p.frames; ++f) {
    bool one = false;
    for (int a : ankles) one = one || glm::length(p.at(f, a) - p.at(f - 1, a)) < cm;
    n += one;
  }
  return n;
}

TEST(FootLock, HoldsThePlantedAnklesAndCutsTheSliding) {
  const Clip c = gliding(12, 0.6f);  // 12 cm/s: slow enough to count as contact
  FootContacts fc;
  std::string error;
  ASSERT_TRUE(foot_contacts(c, ContactParams{}, &fc, &error)) << error;
  for (int f = 0; f < 12; ++f) ASSERT_TRUE(fc.left[f] && fc.right[f]) << f;
  Clip locked;
  ASSERT_TRUE(lock_feet(c, fc, &locked, &error)) << error;
  const Positions before(c), after(locked);
  const int ankle = c.skeleton.find("LeftFoot");
  for (int f = 1; f < 12; ++f) EXPECT_LT(glm::length(after.at(f, ankle) - after.at(0, ankle)), kHeldCm) << f;
  EXPECT_GT(foot_sliding_cm(before), 0.5);
  EXPECT_LT(foot_sliding_cm(after), 0.2 * foot_sliding_cm(before));
  // The root, the spine and the arms do not move.
  EXPECT_EQ(locked.root_positions, c.root_positions);
  const int head = c.skeleton.find("Head");
  for (int f = 0; f < 12; ++f) EXPECT_LT(glm::length(after.at(f, head) - before.at(f, head)), 1e-4f);
}

TEST(FootLock, APinnedFrameKeepsItsPoseAndAnchorsItsStance) {
  const Clip c = gliding(12, 0.6f);
  FootContacts fc;
  std::string error;
  ASSERT_TRUE(foot_contacts(c, ContactParams{}, &fc, &error)) << error;
  Clip locked;
  ASSERT_TRUE(lock_feet(c, fc, &locked, &error, {6})) << error;
  const int J = c.num_joints();
  // The key's frame is untouched, bit for bit, and the stance stands at its ankle.
  EXPECT_TRUE(std::equal(c.frame_rotations(6), c.frame_rotations(6) + J, locked.frame_rotations(6)));
  const Positions before(c), after(locked);
  const int ankle = c.skeleton.find("LeftFoot");
  for (int f = 0; f < 12; ++f) EXPECT_LT(glm::length(after.at(f, ankle) - before.at(6, ankle)), 0.05f) << f;
}

// A stance held 8 cm behind where the clip has the ankle by its last frame
// lets go over a few frames, and the swing to the next stance carries the
// offset there: the ankle never jumps (the lock used to snap back in one
// frame: JS 7.3 -> 22 m/s^2 in the editor).
TEST(FootLock, ALockLetsGoWithoutAPop) {
  const Clip c = gliding(40, 0.6f);
  FootContacts fc;
  std::string error;
  ASSERT_TRUE(foot_contacts(c, ContactParams{}, &fc, &error)) << error;
  for (int f = 0; f < 40; ++f) fc.left[f] = fc.right[f] = f < 15 || (f >= 25 && f < 32);
  Clip locked;
  ASSERT_TRUE(lock_feet(c, fc, &locked, &error)) << error;
  const Positions p(locked);
  const int ankle = c.skeleton.find("LeftFoot");
  float largest = 0.0f;
  for (int f = 1; f < 40; ++f) largest = std::max(largest, glm::length(p.at(f, ankle) - p.at(f - 1, ankle)));
  EXPECT_LT(largest, 2.0f);  // a snap back would be the whole 8.4 cm
  for (int f = 1; f < 15; ++f) EXPECT_LT(glm::length(p.at(f, ankle) - p.at(0, ankle)), kHeldCm) << f;
  for (int f = 26; f < 32; ++f) EXPECT_LT(glm::length(p.at(f, ankle) - p.at(25, ankle)), kHeldCm) << f;
  // Past the last stance the clip's own ankle comes back.
  const Positions raw(c);
  EXPECT_LT(glm::length(p.at(39, ankle) - raw.at(39, ankle)), 0.05f);
  EXPECT_LT(joint_smoothness(p), 1.0);  // m/s^2; the raw glide has 0
}

// A stance the body walks away from (1.2 m in 40 frames, the feet "planted"
// throughout) is held only while the leg reaches; then it stands again
// where the foot is, instead of pulling the leg straight after a spot far
// behind.
TEST(FootLock, AStanceTheBodyLeavesIsLetGoWhereTheLegCannotReach) {
  const Clip c = gliding(40, 3.0f);
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error)) << error;
  const Positions p(locked), raw(c);
  const Skeleton& sk = c.skeleton;
  const int ankle = sk.find("LeftFoot"), knee = sk.find("LeftLeg"), hip = sk.find("LeftUpLeg");
  const float leg = glm::length(raw.at(0, knee) - raw.at(0, hip)) + glm::length(raw.at(0, ankle) - raw.at(0, knee));
  for (int f = 0; f < 40; ++f) EXPECT_LT(glm::length(p.at(f, ankle) - p.at(f, hip)), leg) << f;
  EXPECT_LT(glm::length(p.at(3, ankle) - p.at(0, ankle)), kHeldCm);  // held while it reaches
  EXPECT_LT(glm::length(p.at(39, ankle) - raw.at(39, ankle)), 40.0f);  // never far behind
}

// Where the leg can no longer reach the held ankle, the foot first rolls on
// its planted toes (the heel lifts, as at a captured toe-off) before it is
// let go: the toes stay while the ankle rises. Without the roll the whole
// foot slid after the body from there (stance 0.69 on the editor's 1.5 m/s
// walk with Lock feet, docs/results.md D).
TEST(FootLock, AFootTheLegCannotReachRollsOnItsToesFirst) {
  const Clip c = gliding(40, 3.0f);
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error)) << error;
  const Positions p(locked);
  // Both feet "planted": one steps early (AShuffleBecomesStepsTakenInTurn),
  // the other stands and rolls: the one whose toes stay.
  int ankle = -1, toes = -1, lift = 0;  // lift: the first frame the held ankle leaves its place
  float stayed = 1e9f;
  for (const char* side : {"Left", "Right"}) {
    const int a = c.skeleton.find(std::string(side) + "Foot"), t = c.skeleton.find(std::string(side) + "ToeBase");
    int l = 1;
    while (l < 30 && glm::length(p.at(l, a) - p.at(0, a)) < kHeldCm) ++l;
    const float moved = glm::length(p.at(l + 2, t) - p.at(0, t));
    if (moved < stayed) ankle = a, toes = t, lift = l, stayed = moved;
  }
  ASSERT_LT(lift, 30);
  ASSERT_GT(lift, 1);
  for (int f = lift; f < lift + 3; ++f) {
    EXPECT_LT(glm::length(p.at(f, toes) - p.at(0, toes)), kHeldCm) << f;  // the toes stay
    EXPECT_GT(p.at(f, ankle).y, p.at(0, ankle).y + 0.2f * (f - lift + 1)) << f;  // the heel rises
  }
}

// At a brisk walk the model's stride outruns its legs: the rolling foot's
// toes would leave the floor frames before the other foot lands (stance
// 0.85 on the editor's 1.5 m/s walk with Lock feet). They now stay while
// the pelvis sinking up to 5 cm lets the leg reach: here on frames where,
// at the clip's own pelvis height, not even a straight leg and foot could.
TEST(FootLock, RollingToesHoldWhileThePelvisSinksALittle) {
  const Clip c = gliding(40, 3.0f);
  FootContacts fc = every_frame(c, 0);
  std::fill(fc.left.begin(), fc.left.end(), 1);
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, fc, &locked, &error)) << error;
  const Skeleton& sk = c.skeleton;
  const Positions before(c), p(locked);
  const int hip = sk.find("LeftUpLeg"), ankle = sk.find("LeftFoot"), toes = sk.find("LeftToeBase");
  const float reach = glm::length(sk.offsets[sk.find("LeftLeg")]) + glm::length(sk.offsets[ankle]) +
                      glm::length(sk.offsets[toes]);  // hip to toes, all straight
  int beyond = 0;
  for (int f = 1; f < 40 && glm::length(p.at(f, toes) - p.at(0, toes)) < kHeldCm; ++f)
    beyond += glm::length(before.at(f, hip) - p.at(0, toes)) > reach;
  EXPECT_GE(beyond, 1) << "frames the toes held beyond the unsunk leg's reach";
  for (int f = 0; f < 40; ++f) {
    const float sunk = c.root_positions[f].y - locked.root_positions[f].y;
    EXPECT_GE(sunk, 0.0f) << f;
    EXPECT_LE(sunk, 5.0f + 1e-3f) << f;
  }
}

// Walking backwards with both feet "planted" throughout (a shuffle: the
// model does this strafing and backwards), neither foot can roll on its
// toes. The lock used to let both go at once, where neither leg reached any
// more, and slide them along the ground together (stance 0.72 on the
// editor's backwards walk); now they take turns, one standing while the
// other steps, lifted, to land ahead.
TEST(FootLock, AShuffleBecomesStepsTakenInTurn) {
  const Clip c = gliding(60, -3.0f);
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error)) << error;
  const Positions p(locked);
  const int ankles[2] = {c.skeleton.find("LeftFoot"), c.skeleton.find("RightFoot")};
  float lifted[2] = {0.0f, 0.0f};
  for (int f = 1; f < 60; ++f)
    for (int s = 0; s < 2; ++s) lifted[s] = std::max(lifted[s], p.at(f, ankles[s]).y - p.at(0, ankles[s]).y);
  EXPECT_GE(frames_a_foot_stands(p, c.skeleton, 1.0f), 54) << "of 59 frames";
  for (float l : lifted) EXPECT_GT(l, 2.0f);  // a step, not a slide
  EXPECT_LT(glm::length(p.at(59, ankles[0]) - Positions(c).at(59, ankles[0])), 40.0f);  // it keeps up
}

// The model's swing slower than its body (strafing, backwards): the right
// foot in the air for 30 frames while the body glides on and the left leg,
// held, soon cannot reach. Stepping the left then would leave neither foot
// standing; the right lands early instead and the left steps after it.
TEST(FootLock, ASwingSlowerThanTheBodyLandsEarly) {
  const int frames = 60;
  const Clip c = gliding(frames, -3.0f);
  FootContacts fc = every_frame(c, 1);
  for (int f = 10; f < 40; ++f) fc.right[f] = 0;
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, fc, &locked, &error)) << error;
  const Positions p(locked);
  const int ankles[2] = {c.skeleton.find("LeftFoot"), c.skeleton.find("RightFoot")};
  int neither = 0, right_stands = 0;
  for (int f = 1; f < frames; ++f) {
    bool still[2];
    for (int s = 0; s < 2; ++s) still[s] = glm::length(p.at(f, ankles[s]) - p.at(f - 1, ankles[s])) < 1.0f;
    neither += !still[0] && !still[1];
    right_stands += f >= 10 && f < 40 && still[1];
  }
  EXPECT_GT(right_stands, 5) << "the right foot stands inside the model's swing";
  EXPECT_LE(neither, 6) << "of 59 frames";
}

// ... but not a run's: where both feet are in the air (a flight) the swing
// is the model's and is left as it is.
TEST(FootLock, ARunsFlightIsNotCutShort) {
  const int frames = 60;
  const Clip c = gliding(frames, -3.0f);
  FootContacts fc = every_frame(c, 1);
  for (int f = 10; f < 40; ++f) fc.left[f] = 0;
  for (int f = 20; f < 30; ++f) fc.right[f] = 0;
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, fc, &locked, &error)) << error;
  const Positions p(locked);
  const int ankle = c.skeleton.find("LeftFoot");
  for (int f = 11; f < 40; ++f)
    EXPECT_GE(glm::length(p.at(f, ankle) - p.at(f - 1, ankle)), 1.0f) << "frame " << f << " of the left swing";
}

// A body that stopped with its left foot a stride behind and then stands
// with its feet under it (frames 40 on, as the generator stands a body where
// the path stops): held where it came down, the left foot would stay
// behind; where the clip stands of itself it steps up and stands there.
TEST(FootLock, AtAStandTheHeldFootStepsToWhereTheClipStands) {
  const int frames = 60;
  Clip c = gliding(frames, 0.0f);
  const Skeleton& sk = c.skeleton;
  for (int f = 0; f < 36; ++f)  // the left thigh swung back 0.5 rad, easing forward over frames 30-35
    c.frame_rotations(f)[sk.find("LeftUpLeg")] =
        quat_from_axis_angle(Vec3(1, 0, 0), -0.5f * std::min(1.0f, (36 - f) / 6.0f));
  const FootContacts fc = every_frame(c, 1);
  const std::vector<FrameSpan> rest = {{0, frames - 1}}, standing = {{40, frames - 1}};
  Clip stays, steps;
  std::string error;
  ASSERT_TRUE(lock_feet(c, fc, &stays, &error, {}, rest)) << error;
  ASSERT_TRUE(lock_feet(c, fc, &steps, &error, {}, rest, standing)) << error;
  const Positions raw(c), a(stays), b(steps);
  const int ankle = sk.find("LeftFoot"), right = sk.find("RightFoot");
  EXPECT_GT(glm::length(raw.at(0, ankle) - raw.at(59, ankle)), 15.0f);  // a stride behind where it stands
  EXPECT_LT(glm::length(a.at(59, ankle) - raw.at(0, ankle)), 1.0f);     // held where it came down
  for (int f = 40; f < frames; ++f) {
    EXPECT_LT(glm::length(b.at(f, ankle) - raw.at(f, ankle)), 0.5f) << f;  // stands where the clip does
    EXPECT_LT(glm::length(b.at(f, right) - raw.at(f, right)), 0.5f) << f;  // the other was there already
  }
  float lift = 0.0f;  // a step, not a slide
  for (int f = 30; f < 40; ++f) lift = std::max(lift, b.at(f, ankle).y - raw.at(59, ankle).y);
  EXPECT_GT(lift, 2.0f);
}

// Both feet held away from the stand (one a stride behind, one ahead): they
// step in turn, and the first to step lands where the clip will stand, not
// where its foot is while the clip settles (it came down a stride back in
// the editor, one foot left behind for good).
TEST(FootLock, AtAStandBothFeetStepThereInTurn) {
  const int frames = 60;
  Clip c = gliding(frames, 0.0f);
  const Skeleton& sk = c.skeleton;
  for (int f = 0; f < 40; ++f) {  // the thighs swung apart, closing over frames 30-39
    const float apart = 0.5f * std::min(1.0f, (40 - f) / 10.0f);
    c.frame_rotations(f)[sk.find("LeftUpLeg")] = quat_from_axis_angle(Vec3(1, 0, 0), -apart);
    c.frame_rotations(f)[sk.find("RightUpLeg")] = quat_from_axis_angle(Vec3(1, 0, 0), apart);
  }
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error, {}, {{0, frames - 1}}, {{40, frames - 1}})) << error;
  const Positions raw(c), p(locked);
  for (const char* name : {"LeftFoot", "RightFoot"}) {
    const int ankle = sk.find(name);
    EXPECT_GT(glm::length(raw.at(0, ankle) - raw.at(59, ankle)), 15.0f) << name;
    for (int f = 40; f < frames; ++f) EXPECT_LT(glm::length(p.at(f, ankle) - raw.at(f, ankle)), 0.5f) << name << " " << f;
  }
  // They step in turn: both feet move together on no two frames running
  // (one frame where the first lands as the second lifts).
  const int l = sk.find("LeftFoot"), r = sk.find("RightFoot");
  auto both_move = [&](int f) {
    return glm::length(p.at(f, l) - p.at(f - 1, l)) > 0.05f && glm::length(p.at(f, r) - p.at(f - 1, r)) > 0.05f;
  };
  for (int f = 2; f < frames; ++f) EXPECT_FALSE(both_move(f) && both_move(f - 1)) << f;
}

// The body walking backwards at 3 cm a frame on straight legs.
Clip backwards_on_straight_legs(int frames) {
  Clip c = test::still_clip(test::world_aligned_skeleton(), frames, 20.0f);
  for (int f = 0; f < frames; ++f) c.root_positions[f] += Vec3(0, 0, -3.0f * f);
  return c;
}

// Walking backwards on straight legs, both feet "planted" (a shuffle, as
// the model walks backwards, strafes and turns tightly): a held foot is out
// of reach as soon as the body moves on, so the IK fell short and dragged
// it (a foot still to a millimetre on 18 of 59 frames). The pelvis now
// sinks (10 cm at most, easing) so that the held leg reaches (a foot still
// to a millimetre on 50 frames; 49 since the leg straightens softly, its
// held ankle creeping by under a millimetre a frame at full stretch); a
// key's frame keeps its pose.
TEST(FootLock, APelvisSinksSoThatAStraightLegReachesItsFoot) {
  const int frames = 60;
  const Clip c = backwards_on_straight_legs(frames);
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error)) << error;
  EXPECT_GE(frames_a_foot_stands(Positions(locked), c.skeleton, 0.1f), 45) << "of 59, a foot still to a millimetre";
  float deepest = 0.0f;
  for (int f = 0; f < frames; ++f) {
    const Vec3 sunk = c.root_positions[f] - locked.root_positions[f];
    EXPECT_EQ(sunk.x, 0.0f);
    EXPECT_EQ(sunk.z, 0.0f);
    EXPECT_GE(sunk.y, 0.0f) << f;
    EXPECT_LE(sunk.y, 10.0f + 1e-3f) << f;
    if (f > 0) {
      EXPECT_LT(std::fabs(locked.root_positions[f].y - locked.root_positions[f - 1].y), 2.0f) << f;  // eases
    }
    deepest = std::max(deepest, sunk.y);
  }
  EXPECT_GT(deepest, 5.0f);
  const int key = 30;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error, {key})) << error;
  EXPECT_EQ(locked.root_positions[key], c.root_positions[key]);
  for (int j = 0; j < c.skeleton.num_joints(); ++j) EXPECT_EQ(locked.frame_rotations(key)[j], c.frame_rotations(key)[j]) << j;
}

TEST(FootLock, FeetInTheAirAreLeftAlone) {
  const Clip c = gliding(10, 0.6f);
  FootContacts fc = every_frame(c, 0);
  std::string error;
  Clip locked;
  ASSERT_TRUE(lock_feet(c, fc, &locked, &error)) << error;
  EXPECT_EQ(locked.rotations, c.rotations);
  fc.num_frames = 3;
  EXPECT_FALSE(lock_feet(c, fc, &locked, &error));
}

TEST(FootLock, AGeneratedClipUsesTheModelsContactsWhenItHasThem) {
  // 40 cm/s: too fast for the velocity rule to call a contact, but the model
  // says the feet are planted; its contacts are what locks.
  Clip c = gliding(6, 2.0f);
  for (Vec3& r : c.root_positions) r.y += 4.0f;  // the toes on the floor (y = 0), as the model's stand
  std::string error;
  Clip by_rule, by_model;
  ASSERT_TRUE(lock_generated_feet(c, {}, &by_rule, &error)) << error;
  EXPECT_EQ(by_rule.rotations, c.rotations);  // no contact found: nothing held
  const std::vector<float> planted(6 * 4, 0.9f);
  ASSERT_TRUE(lock_generated_feet(c, planted, &by_model, &error)) << error;
  EXPECT_LT(foot_sliding_cm(Positions(by_model)), 0.2 * foot_sliding_cm(Positions(c)));
  // Probabilities for another rig or length are an error, not a guess.
  EXPECT_FALSE(lock_generated_feet(c, std::vector<float>(6 * 3, 0.9f), &by_model, &error));
  EXPECT_NE(error.find("foot joints"), std::string::npos) << error;
}

// Where a held foot is at the edge of the leg's reach (here walking
// backwards on straight legs, as the model strafes), the exact IK snapped
// the knee straight for a frame and back whenever the target passed the
// leg's length; the soft IK keeps the knee's path smooth.
TEST(FootLock, AKneeAtTheEdgeOfReachDoesNotSnap) {
  const int frames = 60;
  const Clip c = backwards_on_straight_legs(frames);
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error)) << error;
  const Positions p(locked);
  float worst = 0.0f;  // m/s^2
  for (const char* knee : {"LeftLeg", "RightLeg"}) {
    const int k = c.skeleton.find(knee);
    for (int f = 1; f + 1 < frames; ++f)
      worst = std::max(worst, glm::length(p.at(f + 1, k) - 2.0f * p.at(f, k) + p.at(f - 1, k)) * p.fps * p.fps / 100.0f);
  }
  EXPECT_LT(worst, 30.0f);  // 36 with the exact IK, 24 with the soft
}

// A leg the clip has straight, or bent backwards a hair, has no bending
// plane of its own: when the lock must bend it (here the pelvis goes down
// 8 cm over the feet), the knee bends forwards, where the toes point (+Z),
// not backwards or sideways. It used to bend it backwards as the
// hyperextended knee led (and flip from frame to frame: a knee jolt of
// 100+ m/s^2 at a brisk walk's stance).
TEST(FootLock, AStraightLegsKneeBendsTowardsTheToes) {
  const int frames = 20;
  Clip c = test::still_clip(test::world_aligned_skeleton(), frames, 20.0f);
  const Skeleton& sk = c.skeleton;
  for (int f = 0; f < frames; ++f) {
    for (const char* leg : {"LeftLeg", "RightLeg"})
      c.frame_rotations(f)[sk.find(leg)] = quat_from_axis_angle(Vec3(1, 0, 0), -0.1f);
    c.root_positions[f].y -= 8.0f * f / (frames - 1);
  }
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_feet(c, every_frame(c, 1), &locked, &error)) << error;
  const Positions before(c), p(locked);
  for (const char* side : {"Left", "Right"}) {
    const int hip = sk.find(std::string(side) + "UpLeg"), knee = sk.find(std::string(side) + "Leg"),
              ankle = sk.find(std::string(side) + "Foot");
    for (int f = 1; f < frames; ++f) {
      EXPECT_LT(glm::length(p.at(f, ankle) - before.at(0, ankle)), kHeldCm) << side << " " << f;  // held
      const Vec3 h = p.at(f, hip), a = p.at(f, ankle), k = p.at(f, knee);
      const Vec3 u = glm::normalize(a - h), off = (k - h) - glm::dot(k - h, u) * u;  // the knee off the hip-ankle line
      EXPECT_GT(off.z, 0.0f) << side << " " << f;
      EXPECT_LT(std::fabs(off.x), 0.2f * glm::length(off) + 1e-3f) << side << " " << f;
    }
    EXPECT_GT(glm::length(p.at(frames - 1, knee) - before.at(frames - 1, knee)), 2.0f) << side;  // it did bend
  }
}

// The model sinks a foot into the floor on tight turns and runs; a
// generated clip's lock lifts it back to the floor (y = 0, 2 cm of slack),
// but not on a key's frame.
TEST(FootLock, AGeneratedClipsFootIsLiftedOutOfTheFloor) {
  const int frames = 20, key = 9;
  Clip c = gliding(frames, 0.6f);
  for (int f = 0; f < frames; ++f) c.root_positions[f].y += f >= 8 && f <= 11 ? -4.0f : 4.0f;  // a dip
  const Skeleton& sk = c.skeleton;
  const int feet[4] = {sk.find("LeftFoot"), sk.find("LeftToeBase"), sk.find("RightFoot"), sk.find("RightToeBase")};
  auto lowest = [&](const Clip& clip, int f) {
    const Positions p(clip);
    float y = 1e9f;
    for (int j : feet) y = std::min(y, p.at(f, j).y);
    return y;
  };
  EXPECT_LT(lowest(c, 10), -5.0f);
  Clip locked;
  std::string error;
  ASSERT_TRUE(lock_generated_feet(c, {}, &locked, &error, {key})) << error;
  for (int f = 0; f < frames; ++f) {
    if (f == key) continue;
    EXPECT_GT(lowest(locked, f), -2.05f) << f;
  }
  EXPECT_LT(lowest(locked, key), -5.0f);  // the key's pose stands as it was asked
  EXPECT_EQ(locked.root_positions[key], c.root_positions[key]);
  for (int j = 0; j < sk.num_joints(); ++j) EXPECT_EQ(locked.frame_rotations(key)[j], c.frame_rotations(key)[j]) << j;
}

}  // namespace

#include "skeleton/symmetry.h"

#include <gtest/gtest.h>

#include "clip_fixtures.h"

using namespace mofa;

namespace {

std::string partner_of(const std::string& name, Side* side) {
  std::string p;
  *side = side_from_name(name, &p);
  return *side == Side::kCentre ? "" : p;
}

}  // namespace

TEST(SideFromName, ReadsTheCommonConventions) {
  Side s;
  EXPECT_EQ(partner_of("Foot_L", &s), "Foot_R");
  EXPECT_EQ(s, Side::kLeft);
  EXPECT_EQ(partner_of("Toes_R", &s), "Toes_L");
  EXPECT_EQ(s, Side::kRight);
  EXPECT_EQ(partner_of("LeftUpLeg", &s), "RightUpLeg");
  EXPECT_EQ(s, Side::kLeft);
  EXPECT_EQ(partner_of("mixamorig:RightHand", &s), "mixamorig:LeftHand");
  EXPECT_EQ(s, Side::kRight);
  EXPECT_EQ(partner_of("left_hip", &s), "right_hip");
  EXPECT_EQ(partner_of("L_Knee", &s), "R_Knee");
  EXPECT_EQ(partner_of("LHipJoint", &s), "RHipJoint");
  EXPECT_EQ(partner_of("thigh.l", &s), "thigh.r");
  EXPECT_EQ(partner_of("HandR", &s), "HandL");
  EXPECT_EQ(s, Side::kRight);
}

TEST(SideFromName, LeavesCentreNamesAlone) {
  Side s;
  for (const char* name : {"Hips", "Spine", "Lowerback", "LowerBack", "Neck", "Root", "Head", "pelvis"}) {
    EXPECT_EQ(partner_of(name, &s), "") << name;
    EXPECT_EQ(s, Side::kCentre) << name;
  }
}

TEST(FindSymmetry, PairsBothTestRigs) {
  for (const Skeleton& sk : {test::world_aligned_skeleton(), test::bandai_like_skeleton()}) {
    Symmetry sym;
    std::string error;
    ASSERT_TRUE(find_symmetry(sk, &sym, &error)) << error;
    EXPECT_EQ(sym.num_pairs, 8);
    for (int j = 0; j < sk.num_joints(); ++j) {
      EXPECT_EQ(sym.partner[sym.partner[j]], j);
      if (sym.side[j] == Side::kCentre) {
        EXPECT_EQ(sym.partner[j], j) << sk.names[j];
      }
    }
  }
}

TEST(FindSymmetry, CentreWhenThePartnerIsMissing) {
  Skeleton sk = test::world_aligned_skeleton();
  test::add_joint(&sk, "LeftEyeProp", "Head", Vec3(3, 2, 8));  // no RightEyeProp
  Symmetry sym;
  std::string error;
  ASSERT_TRUE(find_symmetry(sk, &sym, &error)) << error;
  const int j = sk.find("LeftEyeProp");
  EXPECT_EQ(sym.side[j], Side::kCentre);
  EXPECT_EQ(sym.partner[j], j);
}

TEST(FindSymmetry, RejectsPairsThatDisagreeWithTheHierarchy) {
  Skeleton sk = test::world_aligned_skeleton();
  sk.names[sk.find("LeftHand")] = "LeftHandle";  // RightHandle absent: centre
  sk.names[sk.find("RightHand")] = "Grip";       // so a centre joint hangs off a left one
  Symmetry sym;
  std::string error;
  EXPECT_FALSE(find_symmetry(sk, &sym, &error));
  EXPECT_NE(error.find("hierarchy"), std::string::npos) << error;
}

TEST(FindSymmetry, FailsWithoutPairs) {
  Skeleton sk;
  test::add_joint(&sk, "Root", "", Vec3(0));
  test::add_joint(&sk, "Spine", "Root", Vec3(0, 10, 0));
  Symmetry sym;
  std::string error;
  EXPECT_FALSE(find_symmetry(sk, &sym, &error));
  EXPECT_NE(error.find("no left/right"), std::string::npos) << error;
}

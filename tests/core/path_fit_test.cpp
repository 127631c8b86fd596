// Following a drawn path at the slow time scale only (model/path_fit.h): the
// root's drift from the path goes, its gait's sway stays.
#include "model/path_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clip/representation.h"
#include "clip_fixtures.h"
#include "retarget/body_groups.h"

namespace mofa {
namespace {

constexpr int kJ = 2, kC = motion_feature_size(kJ), kOff = trajectory_offset(kJ), kT = 120;

// Rows whose root walks +Z at 7 cm a frame, 30 cm off to the side of the
// path, swaying 3 cm at the step frequency (10 frames), facing 0.3 rad off.
std::vector<float> drifting_rows() {
  std::vector<float> rows(static_cast<size_t>(kT) * kC, 0.0f);
  for (int f = 0; f < kT; ++f) {
    float* r = &rows[static_cast<size_t>(f) * kC + kOff];
    r[kTrajRootX] = 30.0f + 3.0f * std::sin(6.2832f * f / 10.0f);
    r[kTrajRootZ] = 7.0f * f;
    r[kTrajHeadingCos] = std::cos(0.3f);
    r[kTrajHeadingSin] = std::sin(0.3f);
  }
  return rows;
}

PathTarget straight_path() {
  PathTarget t;
  t.frames = kT;
  t.value.assign(kT * 3, 0.0f);
  t.mask.assign(kT * 3, 1.0f);
  for (int f = 0; f < kT; ++f) t.value[f * 3 + 1] = 7.0f * f;  // x 0, heading 0
  return t;
}

TEST(PathFit, TheDriftGoesAndTheSwayStays) {
  std::vector<float> rows = drifting_rows();
  fit_root_to_path(rows.data(), kT, kC, kOff, straight_path(), 10.0f);
  for (int f = 30; f < 90; ++f) {  // away from the ends
    const float* r = &rows[static_cast<size_t>(f) * kC + kOff];
    const float sway = 3.0f * std::sin(6.2832f * f / 10.0f);
    EXPECT_NEAR(r[kTrajRootX], sway, 0.6f) << f;  // on the path, swaying as before
    EXPECT_NEAR(r[kTrajRootZ], 7.0f * f, 1e-3f) << f;
    EXPECT_NEAR(std::atan2(r[kTrajHeadingSin], r[kTrajHeadingCos]), 0.0f, 1e-3f) << f;
    EXPECT_NEAR(std::hypot(r[kTrajHeadingCos], r[kTrajHeadingSin]), 1.0f, 1e-5f);
  }
  // Imputing the path instead would leave x at 0: the sway (and the pulse
  // that plants a foot) is what the fit keeps.
  double sway = 0.0;
  for (int f = 30; f < 90; ++f) sway += std::fabs(rows[static_cast<size_t>(f) * kC + kOff + kTrajRootX]);
  EXPECT_GT(sway / 60.0, 1.5);
}

// A corner cut short: for about a second the root runs 50 cm inside the
// path, faster than the low-pass follows (a 2 m/s hairpin dragged in the
// editor missed its point by 52 cm). The corridor brings it within reach of
// the path and leaves the sway as it was.
TEST(PathFit, ACutCornerIsBroughtIntoTheCorridor) {
  auto cut_corner = [] {
    std::vector<float> rows = drifting_rows();
    for (int f = 0; f < kT; ++f)
      rows[static_cast<size_t>(f) * kC + kOff + kTrajRootX] += 50.0f * std::exp(-0.5f * (f - 60) * (f - 60) / 25.0f);
    return rows;
  };
  auto worst = [](const std::vector<float>& rows) {
    float w = 0.0f;
    for (int f = 0; f < kT; ++f) w = std::max(w, std::fabs(rows[static_cast<size_t>(f) * kC + kOff + kTrajRootX]));
    return w;
  };
  std::vector<float> loose = cut_corner(), held = cut_corner();
  fit_root_to_path(loose.data(), kT, kC, kOff, straight_path(), 10.0f);
  fit_root_to_path(held.data(), kT, kC, kOff, straight_path(), 10.0f, 10.0f);
  EXPECT_GT(worst(loose), 25.0f);  // the fit alone keeps most of the cut
  EXPECT_LE(worst(held), 10.0f);
  for (int f = 10; f < 30; ++f) {  // the sway away from the corner (about 3 cm): 96% of it or more
    const size_t i = static_cast<size_t>(f) * kC + kOff + kTrajRootX;
    EXPECT_NEAR(held[i], loose[i], 0.04f * std::fabs(loose[i])) << f;
    EXPECT_NEAR(held[static_cast<size_t>(f) * kC + kOff + kTrajRootZ], 7.0f * f, 1e-3f) << f;
  }
}

TEST(PathFit, FramesFarFromAnyTargetAreLeftAlone) {
  std::vector<float> rows = drifting_rows();
  PathTarget t = straight_path();
  std::fill(t.mask.begin() + 60 * 3, t.mask.end(), 0.0f);  // the path ends at frame 59
  fit_root_to_path(rows.data(), kT, kC, kOff, t, 5.0f);
  EXPECT_NEAR(rows[static_cast<size_t>(30) * kC + kOff + kTrajRootX], 3.0f * std::sin(6.2832f * 3.0f), 0.8f);
  EXPECT_NEAR(rows[static_cast<size_t>(110) * kC + kOff + kTrajRootX],
              30.0f + 3.0f * std::sin(6.2832f * 11.0f), 1e-4f);
  EXPECT_FALSE(PathTarget{}.any());
}

TEST(BodyGroups, PartsOfTheRigByNameAndTopology) {
  const Skeleton s = test::world_aligned_skeleton();
  auto names = [&](BodyGroup g) {
    std::vector<std::string> out;
    for (int j : body_group_joints(s, g)) out.push_back(s.names[j]);
    return out;
  };
  EXPECT_EQ(names(BodyGroup::kRightArm),
            (std::vector<std::string>{"RightShoulder", "RightArm", "RightForeArm", "RightHand"}));
  EXPECT_EQ(names(BodyGroup::kArms).size(), 8u);
  EXPECT_EQ(names(BodyGroup::kLegs).size(), 8u);
  const std::vector<std::string> upper = names(BodyGroup::kUpperBody);
  EXPECT_EQ(upper.size(), 12u);  // spine, chest, neck, head and both arms
  for (const std::string& n : upper) EXPECT_EQ(n.find("Leg"), std::string::npos) << n;
  for (int g = 0; g < kBodyGroups; ++g) {
    BodyGroup parsed;
    ASSERT_TRUE(parse_body_group(body_group_name(static_cast<BodyGroup>(g)), &parsed));
    EXPECT_EQ(static_cast<int>(parsed), g);
  }
  BodyGroup parsed;
  EXPECT_FALSE(parse_body_group("tail", &parsed));
}

}  // namespace
}  // namespace mofa

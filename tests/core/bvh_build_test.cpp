// BVH builder and writer: the builder's conventions (orders, channels, the
// static root it drops) and read -> write -> read agreement.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "bvh/bvh.h"
#include "bvh_fixtures.h"

namespace mofa {
namespace {

using namespace bvh_fixture;

TEST(BvhBuild, RootTranslationRotationsAndFps) {
  const Clip c = load(kGood + "plain.bvh");
  ASSERT_EQ(c.num_joints(), 5);
  ASSERT_EQ(c.num_frames, 3);
  EXPECT_NEAR(c.fps, 30.0f, 1e-3f);
  expect_near(c.root_positions[0], Vec3(1.5f, 90, -2), 0, "root frame 0");
  expect_near(c.root_positions[2], Vec3(2.5f, 91, -1.5f), 0, "root frame 2");
  expect_near(c.skeleton.offsets[1], Vec3(0, 10, 0), 0, "Spine offset");
  EXPECT_EQ(c.skeleton.parents, (std::vector<int>{-1, 0, 1, 0, 3}));
  EXPECT_EQ(c.skeleton.has_end_site[2], 1);
  expect_near(c.skeleton.end_sites[2], Vec3(0, 8, 0), 0, "Head end site");
  // ZXY: R = Rz(a) Rx(b) Ry(c) for "Zrotation Xrotation Yrotation" a b c.
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[0], axis(Z, 10) * axis(X, 20) * axis(Y, 30), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[1], axis(Z, 5) * axis(X, -5) * axis(Y, 2.5f), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(2)[4], axis(Z, 100) * axis(X, -120) * axis(Y, 170), 1e-5f));
}

TEST(BvhBuild, XyzOrder) {
  const Clip c = load(kGood + "xyz_order.bvh");
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[1], axis(X, 5) * axis(Y, -5) * axis(Z, 2.5f), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(1)[0], axis(X, 15) * axis(Y, -25) * axis(Z, 35), 1e-5f));
}

// Channels in any order, positions and rotations interleaved; each joint
// composes rotations in its own order.
TEST(BvhBuild, MixedOrders) {
  const Clip c = load(kGood + "mixed_order.bvh");
  // Root: Yrotation Xposition Zrotation Yposition Xrotation Zposition.
  expect_near(c.root_positions[0], Vec3(90, 10, 30), 0, "root");
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[0], axis(Y, 1.5f) * axis(Z, -2) * axis(X, 20), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[1], axis(X, 5) * axis(Z, -5) * axis(Y, 2.5f), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[2], axis(Y, 0) * axis(X, 45) * axis(Z, 0), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[3], axis(Z, -10) * axis(Y, 0) * axis(X, 0), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(2)[4], axis(X, 100) * axis(Y, -120) * axis(Z, 170), 1e-5f));
}

// CHANNELS 0 and no CHANNELS line both mean a fixed joint.
TEST(BvhBuild, ZeroChannelJointsAreIdentity) {
  const BvhDocument d = read_doc(kGood + "zero_channel.bvh");
  EXPECT_TRUE(d.joints[1].channels.empty());
  EXPECT_TRUE(d.joints[3].channels.empty());
  EXPECT_EQ(d.joints[2].first_channel, 6);
  EXPECT_EQ(d.joints[4].first_channel, 9);
  const Clip c = load(kGood + "zero_channel.bvh");
  for (int f = 0; f < c.num_frames; ++f) {
    EXPECT_TRUE(same_rotation(c.frame_rotations(f)[1], Quat(1, 0, 0, 0)));
    EXPECT_TRUE(same_rotation(c.frame_rotations(f)[3], Quat(1, 0, 0, 0)));
  }
  EXPECT_TRUE(same_rotation(c.frame_rotations(1)[2], axis(Z, 1) * axis(X, 44) * axis(Y, -1), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(1)[4], axis(Z, -7) * axis(X, -8) * axis(Y, -9), 1e-5f));
}

TEST(BvhBuild, RootWithoutPositionsUsesOffset) {
  const Clip c = load(kGood + "root_rotation_only.bvh");
  for (int f = 0; f < c.num_frames; ++f) expect_near(c.root_positions[f], Vec3(0, 90, 0), 0, "root");
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[0], axis(Z, 10) * axis(X, 20) * axis(Y, 30), 1e-5f));
}

// A non-root position channel replaces the OFFSET; the skeleton keeps frame 0's.
TEST(BvhBuild, NonRootPositionChannelsUseFrameZero) {
  const Clip c = load(kGood + "position_only.bvh");
  expect_near(c.skeleton.offsets[1], Vec3(0.5f, 10, -0.25f), 0, "Spine");
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[1], Quat(1, 0, 0, 0)));
}

TEST(BvhBuild, StaticRootIsCollapsed) {
  const Clip c = load(kGood + "static_root.bvh");
  ASSERT_EQ(c.num_joints(), 2);
  EXPECT_EQ(c.skeleton.names[0], "Hips");
  EXPECT_EQ(c.skeleton.parents, (std::vector<int>{-1, 0}));
  expect_near(c.root_positions[0], Vec3(-2.5f, 89.5f, -6.75f), 0, "root frame 0");
  expect_near(c.root_positions[1], Vec3(-2.25f, 89.25f, -6.5f), 0, "root frame 1");
  expect_near(c.skeleton.offsets[1], Vec3(15.7f, 5e-06f, -5.5e-07f), 0, "Spine from frame 0");
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[0], axis(Z, 79) * axis(X, -43) * axis(Y, -1.5f), 1e-5f));
  EXPECT_TRUE(same_rotation(c.frame_rotations(1)[1], axis(Z, 150) * axis(X, 80) * axis(Y, -150), 1e-5f));

  const Clip kept = load(kGood + "static_root.bvh", false);
  ASSERT_EQ(kept.num_joints(), 3);
  EXPECT_EQ(kept.skeleton.names[0], "joint_Root");
  expect_near(kept.root_positions[1], Vec3(0), 0, "static root");
}

TEST(BvhBuild, RotatingOrBranchingRootIsKept) {
  BvhDocument d = read_doc(kGood + "static_root.bvh");
  d.values[18 + 4] = 0.5f;  // joint_Root's Xrotation, frame 1
  Clip c;
  std::string error;
  ASSERT_TRUE(clip_from_bvh(d, "x.bvh", &c, &error)) << error;
  EXPECT_EQ(c.num_joints(), 3);
  EXPECT_EQ(load(kGood + "plain.bvh").num_joints(), 5);  // two children
}

// A root that does not turn over a child without position channels is the
// skeleton's own root (hips that happen to stay still): written and read
// back, the clip keeps every joint. (Found by the BVH fuzzer: each round
// trip of such a clip dropped its root.)
TEST(BvhBuild, AStillRootOverAChildWithoutPositionsIsKept) {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n JOINT Spine\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n"
      "   OFFSET 0 10 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.05\n0 90 0 0 0 0 10 0 0\n1 90 0 0 0 0 20 0 0\n";
  BvhDocument d;
  Clip c, back;
  std::string error;
  ASSERT_TRUE(parse_bvh(text, "still.bvh", &d, &error)) << error;
  ASSERT_TRUE(clip_from_bvh(d, "still.bvh", &c, &error)) << error;
  EXPECT_EQ(c.num_joints(), 2);
  ASSERT_TRUE(parse_bvh(bvh_text(c), "again.bvh", &d, &error)) << error;
  ASSERT_TRUE(clip_from_bvh(d, "again.bvh", &back, &error)) << error;
  EXPECT_EQ(back.num_joints(), 2);
  EXPECT_EQ(back.skeleton.names, c.skeleton.names);
}

// Four Bandai-Namco clips translate joint_Root: it still folds into Hips,
// and the whole body moves by exactly that translation.
TEST(BvhBuild, TranslatingRootIsCollapsedExactly) {
  const BvhDocument still = read_doc(kGood + "static_root.bvh");
  BvhDocument moved = still;
  moved.values[18 + 2] = 40.0f;  // joint_Root's Zposition, frame 1
  Clip a, b;
  std::string error;
  ASSERT_TRUE(clip_from_bvh(still, "x.bvh", &a, &error)) << error;
  ASSERT_TRUE(clip_from_bvh(moved, "x.bvh", &b, &error)) << error;
  ASSERT_EQ(b.num_joints(), 2);
  expect_near(b.root_positions[1], Vec3(-2.25f, 89.25f, 33.5f), 1e-5f, "root frame 1");
  const std::vector<Vec3> pa = clip_joint_positions(a), pb = clip_joint_positions(b);
  for (int f = 0; f < 2; ++f) {
    const Vec3 shift(0.0f, 0.0f, f == 1 ? 40.0f : 0.0f);
    for (int j = 0; j < 2; ++j) expect_near(pb[f * 2 + j], pa[f * 2 + j] + shift, 1e-4f, "joint " + std::to_string(j));
  }
}

// A static root without position channels: its OFFSET moves into the root.
TEST(BvhBuild, CollapsedRootOffsetIsKept) {
  BvhDocument d;
  d.joints.resize(2);
  d.joints[0].name = "Root";
  d.joints[0].offset = Vec3(1, 2, 3);
  d.joints[0].channels = {BvhChannel::kZrot, BvhChannel::kXrot, BvhChannel::kYrot};
  d.joints[1].name = "Hips";
  d.joints[1].parent = 0;
  d.joints[1].offset = Vec3(0, 90, 0);
  // Its own position channels make Hips the real root (as in the corpus).
  d.joints[1].channels = {BvhChannel::kXpos, BvhChannel::kYpos, BvhChannel::kZpos,
                          BvhChannel::kXrot, BvhChannel::kYrot, BvhChannel::kZrot};
  d.joints[1].first_channel = 3;
  d.num_channels = 9;
  d.num_frames = 1;
  d.frame_time = 0.05;
  d.values = {0, 0, 0, 0, 90, 0, 10, 0, 0};
  Clip c;
  std::string error;
  ASSERT_TRUE(clip_from_bvh(d, "h.bvh", &c, &error)) << error;
  ASSERT_EQ(c.num_joints(), 1);
  expect_near(c.root_positions[0], Vec3(1, 92, 3), 1e-6f, "root");
  EXPECT_NEAR(c.fps, 20.0f, 1e-4f);
  EXPECT_TRUE(same_rotation(c.frame_rotations(0)[0], axis(X, 10), 1e-5f));
}

TEST(BvhBuild, RejectsInconsistentDocuments) {
  const BvhDocument good = read_doc(kGood + "plain.bvh");
  Clip c;
  std::string error;
  BvhDocument d = good;
  d.values.pop_back();
  EXPECT_FALSE(clip_from_bvh(d, "d.bvh", &c, &error));
  EXPECT_EQ(error.rfind("d.bvh:0: ", 0), 0u) << error;
  d = good;
  d.joints[4].first_channel = 16;
  EXPECT_FALSE(clip_from_bvh(d, "d.bvh", &c, &error));
  d = good;
  d.joints[2].parent = 3;
  EXPECT_FALSE(clip_from_bvh(d, "d.bvh", &c, &error));
  d = good;
  d.joints[1].channels.pop_back();
  EXPECT_FALSE(clip_from_bvh(d, "d.bvh", &c, &error));
  d = good;
  d.frame_time = 0;
  EXPECT_FALSE(clip_from_bvh(d, "d.bvh", &c, &error));
  EXPECT_FALSE(clip_from_bvh(BvhDocument{}, "d.bvh", &c, &error));
}

// Keyword case, braces on the name line, names with spaces, "Frames:3",
// '+' signs, exponents, blank lines and no final newline.

// ------------------------------------------------------------ round trip
void expect_same_clip(const Clip& a, const Clip& b, const std::string& what) {
  ASSERT_EQ(a.num_joints(), b.num_joints()) << what;
  ASSERT_EQ(a.num_frames, b.num_frames) << what;
  EXPECT_NEAR(a.fps, b.fps, 1e-4f * a.fps) << what;
  EXPECT_EQ(a.skeleton.names, b.skeleton.names) << what;
  EXPECT_EQ(a.skeleton.parents, b.skeleton.parents) << what;
  EXPECT_EQ(a.skeleton.has_end_site, b.skeleton.has_end_site) << what;
  for (int j = 0; j < a.num_joints(); ++j) {
    expect_near(a.skeleton.offsets[j], b.skeleton.offsets[j], 1e-4f, what + " offset");
    expect_near(a.skeleton.end_sites[j], b.skeleton.end_sites[j], 1e-4f, what + " end site");
  }
  for (int f = 0; f < a.num_frames; ++f) {
    expect_near(a.root_positions[f], b.root_positions[f], 1e-4f, what + " root");
    for (int j = 0; j < a.num_joints(); ++j) {
      ASSERT_TRUE(same_rotation(a.frame_rotations(f)[j], b.frame_rotations(f)[j], 1e-4f))
          << what << " frame " << f << " joint " << j << ": "
          << rotation_distance(a.frame_rotations(f)[j], b.frame_rotations(f)[j]) << " rad";
    }
  }
}

Clip reread(const Clip& clip, const EulerOrder& order) {
  const std::string text = bvh_text(clip, order);
  BvhDocument doc;
  Clip out;
  std::string error;
  EXPECT_TRUE(parse_bvh(text, "written.bvh", &doc, &error)) << error;
  BvhBuildOptions keep;
  keep.collapse_static_root = false;  // the clip as written, nothing dropped
  EXPECT_TRUE(clip_from_bvh(doc, "written.bvh", &out, &error, keep)) << error;
  return out;
}

TEST(BvhRoundTrip, GoodFilesInEveryOrder) {
  for (const std::string& f : bvh_files(kGood)) {
    const Clip clip = load(kGood + f);
    for (const char* name : {"ZXY", "XYZ", "YZX", "ZYX"}) {
      EulerOrder order;
      ASSERT_TRUE(parse_euler_order(name, &order));
      expect_same_clip(clip, reread(clip, order), f + " " + name);
    }
  }
}

// Random rotations, including gimbal lock for the written order.
TEST(BvhRoundTrip, RandomClip) {
  std::mt19937 rng(42);
  std::normal_distribution<float> n(0.0f, 1.0f);
  Clip c;
  const int parents[] = {-1, 0, 1, 2, 2, 0, 5};
  for (int j = 0; j < 7; ++j) {
    c.skeleton.names.push_back("j" + std::to_string(j));
    c.skeleton.parents.push_back(parents[j]);
    c.skeleton.offsets.push_back(Vec3(n(rng), n(rng), n(rng)) * 20.0f);
    const bool leaf = j == 3 || j == 4 || j == 6;
    c.skeleton.end_sites.push_back(leaf ? Vec3(0, 5, 0) : Vec3(0));
    c.skeleton.has_end_site.push_back(leaf);
  }
  c.fps = 24.0f;
  c.num_frames = 200;
  EulerOrder zxy;
  for (int f = 0; f < c.num_frames; ++f) {
    c.root_positions.push_back(Vec3(n(rng), n(rng), n(rng)) * 300.0f);
    for (int j = 0; j < 7; ++j) {
      Quat q = glm::normalize(Quat(n(rng), n(rng), n(rng), n(rng)));
      // ZXY's middle angle at +-90 degrees.
      if (f % 10 == 0) q = quat_from_euler(Vec3(n(rng), (f % 20 ? 1 : -1) * 1.5707964f, n(rng)), zxy);
      c.rotations.push_back(q);
    }
  }
  std::string why;
  ASSERT_TRUE(c.valid(&why)) << why;
  expect_same_clip(c, reread(c, zxy), "random");
}

TEST(BvhWrite, ChannelLayoutAndFiles) {
  const Clip c = load(kGood + "plain.bvh");
  EulerOrder xyz;
  ASSERT_TRUE(parse_euler_order("XYZ", &xyz));
  const std::string text = bvh_text(c, xyz);
  EXPECT_NE(text.find("ROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 6 Xposition Yposition Zposition Xrotation "
                      "Yrotation Zrotation\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"), std::string::npos);
  EXPECT_NE(text.find("End Site"), std::string::npos);
  EXPECT_NE(text.find("MOTION\nFrames: 3\nFrame Time: 0.0333333"), std::string::npos);

  const std::string path = testing::TempDir() + "mofa_bvh_write_test.bvh";
  std::string error;
  ASSERT_TRUE(write_bvh_file(path, c, &error)) << error;
  expect_same_clip(c, load(path, false), "file");
  std::remove(path.c_str());

  EXPECT_FALSE(write_bvh_file("/nonexistent-dir/x.bvh", c, &error));
  EXPECT_EQ(error.rfind("/nonexistent-dir/x.bvh:0: ", 0), 0u) << error;
  Clip broken = c;
  broken.rotations.pop_back();
  EXPECT_FALSE(write_bvh_file(path, broken, &error));
}

// ----------------------------------------------------------------- speed
// The corpus is ~530 MB; the target is >= 100 MB/s per core. The floor here
// is far lower so a busy machine does not fail it, but a quadratic slip or a
// slow float parser would.

}  // namespace
}  // namespace mofa

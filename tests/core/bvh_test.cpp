// BVH reader, builder and writer: the good and bad fixture corpora under
// tests/data/bvh_good and tests/data/bvh_bad, conventions of the builder, and
// read -> write -> read agreement.
#include "bvh/bvh.h"

#include <dirent.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace mofa {
namespace {

constexpr float kDeg = 3.14159265358979f / 180.0f;
const std::string kGood = std::string(MOFA_TEST_DATA) + "/bvh_good/";
const std::string kBad = std::string(MOFA_TEST_DATA) + "/bvh_bad/";

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> bvh_files(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.compare(n.size() - 4, 4, ".bvh") == 0) out.push_back(n);
    }
    closedir(d);
  }
  return out;
}

BvhDocument read_doc(const std::string& path) {
  BvhDocument doc;
  std::string error;
  EXPECT_TRUE(read_bvh_file(path, &doc, &error)) << error;
  return doc;
}

Clip load(const std::string& path, bool collapse = true) {
  Clip clip;
  std::string error;
  BvhBuildOptions options;
  options.collapse_static_root = collapse;
  EXPECT_TRUE(load_bvh_clip(path, &clip, &error, options)) << error;
  return clip;
}

Quat axis(int a, float degrees) {
  Vec3 v(0.0f);
  v[a] = 1.0f;
  return quat_from_axis_angle(v, degrees * kDeg);
}
constexpr int X = 0, Y = 1, Z = 2;

void expect_near(const Vec3& a, const Vec3& b, float tol, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << what << " component " << i;
}

// ------------------------------------------------------------ bad corpus
struct BadCase {
  const char* file;
  int line;
  const char* message;  // a substring the error must contain
};

const BadCase kBadCases[] = {
    {"empty.bvh", 1, "empty file"},
    {"whitespace_only.bvh", 3, "empty file"},
    {"not_hierarchy.bvh", 1, "expected HIERARCHY"},
    {"no_root.bvh", 2, "expected ROOT"},
    {"root_without_name.bvh", 2, "ROOT without a name"},
    {"missing_open_brace.bvh", 7, "expected '{' after JOINT 'Spine'"},
    {"unknown_channel.bvh", 9, "unknown channel 'Wrotation'"},
    {"channel_count_4.bvh", 9, "0, 3 or 6 channels"},
    {"channel_count_huge.bvh", 9, "0, 3 or 6 channels"},
    {"channel_count_not_number.bvh", 9, "bad channel count 'three': expected a whole number"},
    {"channels_too_few_names.bvh", 13, "lists only 2 channels"},
    {"channels_too_many_names.bvh", 13, "lists more channels"},
    {"channel_twice.bvh", 13, "appears twice"},
    {"channels_mixed_three.bvh", 13, "all rotations or all positions"},
    {"channels_six_duplicate.bvh", 5, "appears twice"},
    {"channels_after_child.bvh", 18, "CHANNELS of joint 'Spine' come after its child joints"},
    {"channels_twice.bvh", 10, "second CHANNELS in joint 'Spine'"},
    {"offset_two_numbers.bvh", 12, "OFFSET needs 3 numbers, found 2"},
    {"offset_four_numbers.bvh", 12, "OFFSET has more than 3 numbers"},
    {"offset_nan.bvh", 12, "NaN or infinite"},
    {"offset_not_number.bvh", 8, "bad OFFSET value '1O': expected a number"},
    {"offset_missing.bvh", 18, "joint 'Spine' has no OFFSET"},
    {"end_site_offset_missing.bvh", 16, "End Site of 'Head' has no OFFSET"},
    {"end_site_with_channels.bvh", 16, "unexpected 'CHANNELS' in End Site of 'Head'"},
    {"end_without_site.bvh", 14, "expected 'End Site', found 'End'"},
    {"unknown_keyword.bvh", 9, "unexpected 'CHANELS' in joint 'Spine'"},
    {"extra_close_brace.bvh", 35, "unbalanced '}'"},
    {"missing_close_brace.bvh", 34, "MOTION inside joint 'Hips': missing '}'"},
    {"eof_in_hierarchy.bvh", 19, "unexpected end of file inside joint 'Hips'"},
    {"second_root.bvh", 35, "only one root"},
    {"no_motion.bvh", 35, "expected MOTION, found 'MOTON'"},
    {"motion_missing.bvh", 34, "unexpected end of file, expected MOTION"},
    {"frames_missing.bvh", 36, "expected Frames:, found 'Frame'"},
    {"frames_negative.bvh", 36, "is negative"},
    {"frames_not_integer.bvh", 36, "whole number"},
    {"frames_absurd.bvh", 36, "is absurd"},
    {"frames_times_channels_absurd.bvh", 36, "channels is absurd"},
    {"frames_exceed_data.bvh", 36, "bytes of data follow"},
    {"frame_time_missing.bvh", 37, "expected Frame Time:, found '1.5'"},
    {"frame_time_zero.bvh", 37, "Frame Time must be > 0"},
    {"frame_time_negative.bvh", 37, "Frame Time must be > 0"},
    {"frame_time_nan.bvh", 37, "NaN or infinite"},
    {"frame_time_tiny.bvh", 37, "is absurd"},
    {"truncated_frames.bvh", 40, "unexpected end of file after 3 frames; Frames says 4"},
    {"truncated_mid_line.bvh", 40, "frame 3 has 7 values, expected 18 (truncated file?)"},
    {"too_few_values.bvh", 39, "frame 2 has 17 values, expected 18"},
    {"too_many_values.bvh", 38, "frame 1 has 19 values, expected 18"},
    {"more_frames_than_declared.bvh", 40, "more data after frame 2"},
    {"value_nan.bvh", 39, "NaN or infinite"},
    {"value_inf.bvh", 38, "NaN or infinite"},
    {"value_not_number.bvh", 40, "expected a number, found '4,3'"},
    {"value_out_of_range.bvh", 38, "out of range"},
    {"no_channels_but_frames.bvh", 8, "declares no channels"},
    {"too_deep.bvh", 772, "nested deeper than 256"},
    {"too_wide.bvh", 4098, "more than 1024 joints"},
    {"long_name.bvh", 6, "longer than 256"},
    {"brace_in_name.bvh", 6, "holds a brace"},
    {"binary_garbage.bvh", 1, "binary data"},
    {"binary_in_hierarchy.bvh", 10, "unexpected byte 0x00"},
    {"binary_in_data.bvh", 39, "unexpected byte 0x01"},
    {"crlf_truncated.bvh", 40, "after 3 frames"},
    {"cr_only_bad_value.bvh", 39, "found '4x4'"},
    {"bom_then_garbage.bvh", 1, "expected HIERARCHY, found 'MOTION'"},
};

TEST(BvhBad, EveryFileFailsWithFileLineAndMessage) {
  for (const BadCase& c : kBadCases) {
    const std::string path = kBad + c.file;
    BvhDocument doc;
    std::string error;
    EXPECT_FALSE(read_bvh_file(path, &doc, &error)) << c.file << " parsed";
    const std::string prefix = path + ":" + std::to_string(c.line) + ": ";
    EXPECT_EQ(error.compare(0, prefix.size(), prefix), 0) << "want " << prefix << "\n got " << error;
    EXPECT_NE(error.find(c.message), std::string::npos) << "want '" << c.message << "'\n got " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
  }
}

TEST(BvhBad, CorpusIsLargeAndEveryFileHasACase) {
  std::set<std::string> listed;
  for (const BadCase& c : kBadCases) EXPECT_TRUE(listed.insert(c.file).second) << "listed twice: " << c.file;
  EXPECT_GE(listed.size(), 25u);
  const std::vector<std::string> files = bvh_files(kBad);
  EXPECT_EQ(files.size(), listed.size());
  for (const std::string& f : files) EXPECT_TRUE(listed.count(f)) << f << " has no test case";
}

TEST(BvhBad, MissingFileAndDirectory) {
  BvhDocument doc;
  std::string error;
  EXPECT_FALSE(read_bvh_file(kBad + "no_such_file.bvh", &doc, &error));
  EXPECT_EQ(error.rfind(kBad + "no_such_file.bvh:0: cannot open", 0), 0u) << error;
  EXPECT_FALSE(read_bvh_file(kBad, &doc, &error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
}

// Hostile headers are rejected before anything is allocated from them, and
// nesting never recurses.
TEST(BvhBad, HostileHeadersFailFast) {
  std::string deep = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 200000; ++i) deep += "JOINT a\n{\nOFFSET 0 0 0\n";
  BvhDocument doc;
  std::string error;
  EXPECT_FALSE(parse_bvh(deep, "deep.bvh", &doc, &error));
  EXPECT_NE(error.find("deeper than"), std::string::npos) << error;

  const std::string header = slurp(kGood + "plain.bvh");
  const std::string hierarchy = header.substr(0, header.find("MOTION"));
  for (const char* frames : {"2147483647", "100000000", "4294967296", "9223372036854775807"}) {
    const std::string text = hierarchy + "MOTION\nFrames: " + frames + "\nFrame Time: 0.03\n1 2 3\n";
    EXPECT_FALSE(parse_bvh(text, "big.bvh", &doc, &error)) << frames;
    EXPECT_NE(error.find("big.bvh:"), std::string::npos) << error;
  }
}

// Every prefix and many random corruptions of a valid file either parse or
// give a well-formed error: never a crash (this binary also runs under ASan
// with MOFA_SANITIZE, and the fuzz target goes further).
TEST(BvhBad, TruncationsAndMutationsNeverCrash) {
  for (const char* name : {"plain.bvh", "crlf.bvh", "compact.bvh"}) {
    const std::string text = slurp(kGood + name);
    for (size_t n = 0; n <= text.size(); ++n) {
      BvhDocument doc;
      std::string error;
      if (!parse_bvh(text.substr(0, n), "t.bvh", &doc, &error)) {
        EXPECT_EQ(error.rfind("t.bvh:", 0), 0u) << error;
      } else {
        EXPECT_EQ(doc.values.size(), static_cast<size_t>(doc.num_frames) * doc.num_channels);
      }
    }
  }
  const std::string text = slurp(kGood + "plain.bvh");
  std::mt19937 rng(1234);
  const char alphabet[] = " \t\r\n{}-+.e0123456789xyzNaX\x00\xff";
  for (int i = 0; i < 3000; ++i) {
    std::string t = text;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % t.size();
      const char c = alphabet[rng() % (sizeof alphabet - 1)];
      switch (rng() % 3) {
        case 0:
          t[at] = c;
          break;
        case 1:
          t.insert(t.begin() + at, c);
          break;
        default:
          t.erase(at, 1 + rng() % 8);
          break;
      }
    }
    BvhDocument doc;
    std::string error;
    if (parse_bvh(t, "m.bvh", &doc, &error)) {
      ASSERT_EQ(doc.values.size(), static_cast<size_t>(doc.num_frames) * doc.num_channels);
      Clip clip;
      clip_from_bvh(doc, "m.bvh", &clip, &error);  // may fail, must not crash
    } else {
      ASSERT_EQ(error.rfind("m.bvh:", 0), 0u) << error;
    }
  }
}

// ----------------------------------------------------------- good corpus
TEST(BvhGood, EveryFileLoads) {
  const std::vector<std::string> files = bvh_files(kGood);
  EXPECT_GE(files.size(), 10u);
  for (const std::string& f : files) {
    Clip clip;
    std::string error;
    EXPECT_TRUE(load_bvh_clip(kGood + f, &clip, &error)) << error;
    EXPECT_TRUE(clip.valid(&error)) << f << ": " << error;
  }
}

// Tabs, CRLF, CR-only and a BOM change nothing but the bytes.
TEST(BvhGood, LayoutVariantsGiveTheSameDocument) {
  const BvhDocument want = read_doc(kGood + "plain.bvh");
  for (const char* name : {"tabs.bvh", "crlf.bvh", "cr_only.bvh", "bom.bvh"}) {
    const BvhDocument got = read_doc(kGood + name);
    ASSERT_EQ(got.joints.size(), want.joints.size()) << name;
    for (size_t j = 0; j < want.joints.size(); ++j) {
      EXPECT_EQ(got.joints[j].name, want.joints[j].name) << name;
      EXPECT_EQ(got.joints[j].parent, want.joints[j].parent) << name;
      EXPECT_EQ(got.joints[j].offset, want.joints[j].offset) << name;
      EXPECT_EQ(got.joints[j].channels, want.joints[j].channels) << name;
      EXPECT_EQ(got.joints[j].first_channel, want.joints[j].first_channel) << name;
      EXPECT_EQ(got.joints[j].has_end_site, want.joints[j].has_end_site) << name;
      EXPECT_EQ(got.joints[j].end_site, want.joints[j].end_site) << name;
    }
    EXPECT_EQ(got.num_frames, want.num_frames) << name;
    EXPECT_EQ(got.frame_time, want.frame_time) << name;
    EXPECT_EQ(got.values, want.values) << name;
  }
}

TEST(BvhGood, PlainDocumentStructure) {
  const BvhDocument d = read_doc(kGood + "plain.bvh");
  ASSERT_EQ(d.joints.size(), 5u);
  const char* names[] = {"Hips", "Spine", "Head", "LeftUpLeg", "LeftLeg"};
  const int parents[] = {-1, 0, 1, 0, 3};
  const int first[] = {0, 6, 9, 12, 15};
  const bool end_site[] = {false, false, true, false, true};
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(d.joints[j].name, names[j]);
    EXPECT_EQ(d.joints[j].parent, parents[j]);
    EXPECT_EQ(d.joints[j].first_channel, first[j]);
    EXPECT_EQ(d.joints[j].has_end_site, end_site[j]);
  }
  EXPECT_EQ(d.joints[0].channels.size(), 6u);
  EXPECT_EQ(d.joints[0].channels[3], BvhChannel::kZrot);
  EXPECT_EQ(d.joints[4].end_site, Vec3(0, -40, 5));
  EXPECT_EQ(d.joints[3].offset, Vec3(10, -5, 0));
  EXPECT_EQ(d.num_channels, 18);
  EXPECT_EQ(d.num_frames, 3);
  EXPECT_DOUBLE_EQ(d.frame_time, 0.0333333);
  ASSERT_EQ(d.values.size(), 54u);
  EXPECT_EQ(d.values[0], 1.5f);
  EXPECT_EQ(d.values[18 + 2], -1.75f);
  EXPECT_EQ(d.values[53], 170.0f);
}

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
TEST(BvhGood, LenientSpellings) {
  const BvhDocument d = read_doc(kGood + "compact.bvh");
  ASSERT_EQ(d.joints.size(), 2u);
  EXPECT_EQ(d.joints[1].name, "Left Up Leg");
  EXPECT_EQ(d.joints[0].offset, Vec3(0, 90, 0));
  EXPECT_EQ(d.num_frames, 3);
  EXPECT_EQ(d.values[9], -1.0f);
  EXPECT_EQ(d.values[18], 1.0f);
  EXPECT_EQ(d.values[19], 2.0f);
  EXPECT_EQ(d.values[26], 9.0f);
}

TEST(BvhGood, ZeroFrames) {
  const Clip c = load(kGood + "zero_frames.bvh");
  EXPECT_EQ(c.num_frames, 0);
  EXPECT_NEAR(c.fps, 120.0f, 1e-2f);
}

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
TEST(BvhSpeed, ParsesQuickly) {
  std::string text = slurp(kGood + "static_root.bvh");
  text = text.substr(0, text.find("MOTION"));
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-180.0f, 180.0f);
  std::string rows;
  const int frames = 100000;
  char buf[32];
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < 18; ++i) {
      std::snprintf(buf, sizeof buf, "%s%.6f", i ? " " : "", u(rng));
      rows += buf;
    }
    rows += "\n";
  }
  text += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n" + rows;
  BvhDocument doc;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(parse_bvh(text, "speed.bvh", &doc, &error)) << error;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double mb_s = text.size() / 1e6 / s;
  std::printf("parsed %.1f MB in %.3f s: %.0f MB/s\n", text.size() / 1e6, s, mb_s);
  RecordProperty("MB_per_s", std::to_string(mb_s));
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  EXPECT_GT(mb_s, 40.0);
#endif
}

}  // namespace
}  // namespace mofa

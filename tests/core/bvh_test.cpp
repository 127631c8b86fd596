// BVH reader: the good and bad fixture corpora under tests/data/bvh_good and
// tests/data/bvh_bad, hostile headers, mutations, and its speed.
// bvh_build_test.cpp holds the builder, writer and round trips.
#include "bvh/bvh.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "bvh_fixtures.h"

namespace mofa {
namespace {

using namespace bvh_fixture;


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

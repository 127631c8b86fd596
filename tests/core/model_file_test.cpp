// The model file without LibTorch: round trips, the f16 conversion, every
// way a file can be broken, and the committed version-1 fixture.
#include "io/model_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "disk_full.h"
#include "io/half.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

std::string temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("mofa_model_file_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// An independent bitwise CRC-32 (zlib's), to check docs/file-formats.md and
// to forge files whose checksum is right but whose contents are absurd.
uint32_t reference_crc32(const std::string& s, size_t from) {
  uint32_t c = 0xffffffffu;
  for (size_t i = from; i < s.size(); ++i) {
    c ^= static_cast<unsigned char>(s[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void put_le(std::string* s, size_t at, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) (*s)[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

void fix_crc(std::string* s) { put_le(s, 20, reference_crc32(*s, 24), 4); }

// The version-1 fixture's contents; also what DISABLED_WriteV1Fixture writes.
ModelFile tiny_model() {
  ModelFile m;
  m.config = {{"name", "tiny"}, {"d_model", 4}, {"layers", 1}, {"schedule", "cosine"}};
  m.norm_mean = {0.5f, -1.0f, 2.0f};
  m.norm_std = {1.0f, 0.25f, 3.0f};
  NamedTensor w{"encoder.weight", {2, 3}, StorageDtype::kF32, {1.0f, -2.0f, 3.5f, 0.0f, 0.25f, -0.125f}};
  NamedTensor b{"encoder.bias", {2}, StorageDtype::kF16, {0.1f, -65504.0f}};
  NamedTensor e{"empty", {0, 4}, StorageDtype::kF32, {}};
  NamedTensor s{"step", {}, StorageDtype::kF32, {42.0f}};
  m.tensors = {w, b, e, s};
  return m;
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  // read_model_file must fail, naming the file, and leave the model empty.
  std::string expect_read_error(const std::string& file) {
    ModelFile m;
    m.norm_mean = {1.0f};
    std::string error;
    EXPECT_FALSE(read_model_file(file, &m, &error));
    EXPECT_NE(error.find(file), std::string::npos) << error;
    EXPECT_TRUE(m.tensors.empty() && m.norm_mean.empty());
    return error;
  }

  std::string dir_;
};

// ---------------------------------------------------------------------------
// f16

TEST(ModelFileHalf, EveryHalfRoundTripsAndMidpointsRoundToEven) {
  for (uint32_t h = 0; h < 0x10000; ++h) {
    const float f = f32_from_f16(static_cast<uint16_t>(h));
    if (std::isnan(f)) {
      ASSERT_TRUE(std::isnan(f32_from_f16(f16_from_f32(f))));
      continue;
    }
    ASSERT_EQ(f16_from_f32(f), h) << std::hex << h;
  }
  // Between consecutive finite positive halves the midpoint is exact in
  // float: it goes to the even one, anything off it to the nearer. (The step
  // from 65504 to inf is checked by value below.)
  for (uint16_t h = 0; h < 0x7bff; ++h) {
    const float a = f32_from_f16(h), b = f32_from_f16(static_cast<uint16_t>(h + 1));
    const float mid = a + (b - a) / 2;
    const uint16_t even = (h & 1) ? static_cast<uint16_t>(h + 1) : h;
    ASSERT_EQ(f16_from_f32(mid), even) << h;
    ASSERT_EQ(f16_from_f32(std::nextafter(mid, 0.0f)), h) << h;
    ASSERT_EQ(f16_from_f32(std::nextafter(mid, 1e30f)), h + 1) << h;
    ASSERT_EQ(f16_from_f32(-mid), even | 0x8000) << h;
  }
  EXPECT_EQ(f16_from_f32(65504.0f), 0x7bff);
  EXPECT_EQ(f16_from_f32(65519.996f), 0x7bff);
  EXPECT_EQ(f16_from_f32(65520.0f), 0x7c00);
  EXPECT_EQ(f16_from_f32(1e10f), 0x7c00);
  EXPECT_EQ(f16_from_f32(-std::numeric_limits<float>::infinity()), 0xfc00);
  EXPECT_EQ(f16_from_f32(1e-30f), 0x0000);
  EXPECT_EQ(f16_from_f32(-0.0f), 0x8000);
  EXPECT_TRUE(std::isnan(f32_from_f16(f16_from_f32(std::nanf("")))));
  EXPECT_EQ(f32_from_f16(0x3c00), 1.0f);
  EXPECT_EQ(f32_from_f16(0x0001), std::ldexp(1.0f, -24));
}

// ---------------------------------------------------------------------------
// Round trips

TEST_F(ModelFileTest, RoundTripF32IsExact) {
  ModelFile m = tiny_model();
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 3.0f);
  NamedTensor big{"blocks.0.attn.in_proj_weight", {3, 7, 5}, StorageDtype::kF32, {}};
  for (int i = 0; i < 105; ++i) big.data.push_back(n(rng));
  big.data[0] = std::numeric_limits<float>::denorm_min();
  big.data[1] = -0.0f;
  big.data[2] = std::numeric_limits<float>::infinity();
  big.data[3] = std::numeric_limits<float>::max();
  m.tensors.push_back(big);
  m.tensors[1].dtype = StorageDtype::kF32;  // store the bias as f32 too
  std::string error;
  ASSERT_TRUE(write_model_file(path("a.mofa"), m, /*fp16=*/false, &error)) << error;
  EXPECT_FALSE(fs::exists(path("a.mofa.tmp")));
  ModelFile r;
  ASSERT_TRUE(read_model_file(path("a.mofa"), &r, &error)) << error;
  EXPECT_EQ(r.config, m.config);
  EXPECT_EQ(r.norm_mean, m.norm_mean);
  EXPECT_EQ(r.norm_std, m.norm_std);
  ASSERT_EQ(r.tensors.size(), m.tensors.size());
  for (size_t i = 0; i < m.tensors.size(); ++i) {
    EXPECT_EQ(r.tensors[i].name, m.tensors[i].name);
    EXPECT_EQ(r.tensors[i].shape, m.tensors[i].shape);
    EXPECT_EQ(r.tensors[i].dtype, StorageDtype::kF32);
    ASSERT_EQ(r.tensors[i].data.size(), m.tensors[i].data.size());
    // Bitwise, so -0, NaN and denormals count.
    for (size_t k = 0; k < m.tensors[i].data.size(); ++k) {
      uint32_t a, b;
      std::memcpy(&a, &r.tensors[i].data[k], 4);
      std::memcpy(&b, &m.tensors[i].data[k], 4);
      ASSERT_EQ(a, b) << m.tensors[i].name << "[" << k << "]";
    }
  }
  ASSERT_NE(r.find("step"), nullptr);
  EXPECT_EQ(r.find("nope"), nullptr);
}

TEST_F(ModelFileTest, RoundTripF16WithinHalfPrecisionAndHalfTheSize) {
  ModelFile m;
  m.config = {{"k", 1}};
  m.norm_mean = {0.123456f};
  m.norm_std = {7.654321f};
  std::mt19937 rng(9);
  std::normal_distribution<float> n(0.0f, 10.0f);
  NamedTensor t{"w", {1000}, StorageDtype::kF32, {}};
  for (int i = 0; i < 1000; ++i) t.data.push_back(n(rng));
  t.data[0] = 1e-6f;  // an f16 subnormal: absolute error <= 2^-25
  m.tensors = {t};
  std::string error;
  ASSERT_TRUE(write_model_file(path("h.mofa"), m, /*fp16=*/true, &error)) << error;
  ASSERT_TRUE(write_model_file(path("f.mofa"), m, /*fp16=*/false, &error)) << error;
  EXPECT_LT(fs::file_size(path("h.mofa")), fs::file_size(path("f.mofa")) - 1900);
  ModelFile r;
  ASSERT_TRUE(read_model_file(path("h.mofa"), &r, &error)) << error;
  EXPECT_EQ(r.norm_mean, m.norm_mean);  // statistics stay f32
  EXPECT_EQ(r.norm_std, m.norm_std);
  ASSERT_EQ(r.tensors.size(), 1u);
  EXPECT_EQ(r.tensors[0].dtype, StorageDtype::kF16);
  for (int i = 0; i < 1000; ++i) {
    const float want = t.data[i], got = r.tensors[0].data[i];
    // Round to nearest: half an ulp, 2^-11 relative for normals.
    EXPECT_LE(std::abs(got - want), std::max(std::abs(want) * std::ldexp(1.0f, -11), std::ldexp(1.0f, -25)))
        << i;
  }
}

TEST_F(ModelFileTest, WriteReplacesAtomicallyAndRejectsBadModels) {
  std::string error;
  ASSERT_TRUE(write_model_file(path("m.mofa"), tiny_model(), false, &error)) << error;
  const std::string before = slurp(path("m.mofa"));
  auto rejects = [&](ModelFile m, bool fp16, const char* why) {
    std::string e;
    EXPECT_FALSE(write_model_file(path("m.mofa"), m, fp16, &e)) << why;
    EXPECT_NE(e.find(path("m.mofa")), std::string::npos) << e;
    EXPECT_NE(e.find(why), std::string::npos) << e;
    EXPECT_EQ(slurp(path("m.mofa")), before) << "a failed write must leave the old file";
  };
  ModelFile m = tiny_model();
  m.tensors[0].shape = {3, 3};
  rejects(m, false, "shape [3,3] but 6 values");
  m = tiny_model();
  m.tensors[2].name = "encoder.weight";
  rejects(m, false, "duplicate tensor name 'encoder.weight'");
  m = tiny_model();
  m.tensors[0].name = "";
  rejects(m, false, "tensor name");
  m = tiny_model();
  m.norm_std.pop_back();
  rejects(m, false, "norm_std");
  m = tiny_model();
  m.tensors[0].data[0] = 1e6f;
  rejects(m, true, "outside the f16 range");
  m = tiny_model();
  m.tensors[0].shape = std::vector<int64_t>(9, 1);
  rejects(m, false, "rank 9");
  m = tiny_model();
  m.config = {{"bad", std::string("\xff\xfe")}};
  rejects(m, false, "cannot write model");
  EXPECT_FALSE(fs::exists(path("m.mofa.tmp")));

  std::string e;
  EXPECT_FALSE(write_model_file(path("no/such/dir/m.mofa"), tiny_model(), false, &e));
  EXPECT_NE(e.find("no/such/dir/m.mofa"), std::string::npos) << e;
}

// A write that runs out of space (here: the file size limit, which fails the
// same write() call a full disk does) reports it and leaves the old file.
TEST_F(ModelFileTest, FailedWriteKeepsTheOldFile) {
  std::string error;
  ASSERT_TRUE(write_model_file(path("m.mofa"), tiny_model(), false, &error)) << error;
  const std::string before = slurp(path("m.mofa"));
  ModelFile big = tiny_model();
  big.tensors.push_back({"big", {100000}, StorageDtype::kF32, std::vector<float>(100000, 1.0f)});

  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const bool ok = write_model_file(path("m.mofa"), big, false, &error);
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);

  EXPECT_FALSE(ok);
  EXPECT_NE(error.find(path("m.mofa")), std::string::npos) << error;
  EXPECT_NE(error.find("write failed"), std::string::npos) << error;
  EXPECT_EQ(slurp(path("m.mofa")), before);
  test::expect_no_leftovers(path("m.mofa"));
}

// ---------------------------------------------------------------------------
// Broken files

TEST_F(ModelFileTest, MissingEmptyForeignAndFutureFiles) {
  EXPECT_NE(expect_read_error(path("missing.mofa")).find("cannot open"), std::string::npos);
  spit(path("empty.mofa"), "");
  EXPECT_NE(expect_read_error(path("empty.mofa")).find("empty"), std::string::npos);
  spit(path("text.mofa"), "{\"not\": \"a model\"}\n");
  EXPECT_NE(expect_read_error(path("text.mofa")).find("bad magic"), std::string::npos);
  EXPECT_NE(expect_read_error(dir_).find(dir_), std::string::npos);  // a directory

  std::string error;
  ASSERT_TRUE(write_model_file(path("v.mofa"), tiny_model(), false, &error)) << error;
  std::string bytes = slurp(path("v.mofa"));
  put_le(&bytes, 8, 2, 4);
  spit(path("v2.mofa"), bytes);
  const std::string e2 = expect_read_error(path("v2.mofa"));
  EXPECT_NE(e2.find("version 2 is newer than this build reads (1)"), std::string::npos) << e2;
  put_le(&bytes, 8, 0, 4);
  spit(path("v0.mofa"), bytes);
  EXPECT_NE(expect_read_error(path("v0.mofa")).find("version 0"), std::string::npos);
}

TEST_F(ModelFileTest, EveryTruncationIsAnError) {
  std::string error;
  ASSERT_TRUE(write_model_file(path("t.mofa"), tiny_model(), false, &error)) << error;
  const std::string bytes = slurp(path("t.mofa"));
  ASSERT_GT(bytes.size(), 100u);
  for (size_t n = 0; n < bytes.size(); ++n) {
    spit(path("cut.mofa"), bytes.substr(0, n));
    expect_read_error(path("cut.mofa"));
  }
  spit(path("long.mofa"), bytes + "x");
  expect_read_error(path("long.mofa"));
}

TEST_F(ModelFileTest, EveryFlippedByteIsAnError) {
  std::string error;
  ASSERT_TRUE(write_model_file(path("f.mofa"), tiny_model(), true, &error)) << error;
  const std::string bytes = slurp(path("f.mofa"));
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (unsigned char mask : {0x01, 0x80, 0xff}) {
      std::string b = bytes;
      b[i] = static_cast<char>(b[i] ^ mask);
      spit(path("flip.mofa"), b);
      const std::string e = expect_read_error(path("flip.mofa"));
      if (i >= 24) {
        EXPECT_NE(e.find("checksum"), std::string::npos) << i << ": " << e;
      }
    }
  }
}

// Files with a correct checksum but absurd counts (a writer bug, or made on
// purpose) must fail on the bounds checks, before any allocation.
TEST_F(ModelFileTest, AbsurdCountsWithAValidChecksum) {
  std::string error;
  ModelFile m = tiny_model();
  m.tensors = {{"w", {2, 3}, StorageDtype::kF32, {1, 2, 3, 4, 5, 6}}};
  ASSERT_TRUE(write_model_file(path("ok.mofa"), m, false, &error)) << error;
  const std::string good = slurp(path("ok.mofa"));
  ASSERT_EQ(reference_crc32(good, 24), static_cast<uint32_t>(static_cast<unsigned char>(good[20]) |
                                                             static_cast<unsigned char>(good[21]) << 8 |
                                                             static_cast<unsigned char>(good[22]) << 16 |
                                                             static_cast<unsigned char>(good[23]) << 24));
  // Offsets from docs/file-formats.md.
  const size_t config_size = m.config.dump().size();
  const size_t channels_at = 24 + 4 + config_size;
  const size_t count_at = channels_at + 4 + 8 * m.norm_mean.size();
  const size_t name_at = count_at + 4, rank_at = name_at + 2 + 1 + 1, dims_at = rank_at + 1;
  ASSERT_EQ(good[name_at + 2], 'w');
  ASSERT_EQ(good[rank_at], 2);

  auto forged = [&](size_t at, uint64_t v, int n, const char* want) {
    std::string b = good;
    put_le(&b, at, v, n);
    fix_crc(&b);
    spit(path("forged.mofa"), b);
    const std::string e = expect_read_error(path("forged.mofa"));
    EXPECT_NE(e.find(want), std::string::npos) << e;
  };
  forged(24, 0xffffffffu, 4, "truncated config");
  forged(24 + 4, '[', 1, "not valid JSON");
  forged(channels_at, 0xffffffffu, 4, "channel count 4294967295 too large");
  forged(count_at, 0xffffffffu, 4, "tensor count 4294967295 too large");
  forged(count_at, 2, 4, "truncated");
  forged(count_at, 0, 4, "trailing bytes");
  forged(name_at, 0, 2, "name size 0");
  forged(name_at, 60000, 2, "name size 60000");
  forged(rank_at - 1, 7, 1, "dtype 7 unknown");
  forged(rank_at, 200, 1, "rank 200");
  forged(dims_at, uint64_t{1} << 62, 8, "does not fit");
  forged(dims_at, ~uint64_t{0}, 8, "does not fit");  // -1
  forged(dims_at, 3, 8, "does not fit");
  // Both dims huge, product overflows 64 bits.
  std::string b = good;
  put_le(&b, dims_at, uint64_t{1} << 40, 8);
  put_le(&b, dims_at + 8, uint64_t{1} << 40, 8);
  fix_crc(&b);
  spit(path("overflow.mofa"), b);
  EXPECT_NE(expect_read_error(path("overflow.mofa")).find("does not fit"), std::string::npos);
}

// ---------------------------------------------------------------------------
// Version-1 fixture: tests/data/models/v1_tiny.mofa, written once by
// DISABLED_WriteV1Fixture and committed. It must keep loading, with these
// values, in every later version.

const std::string kFixture = std::string(MOFA_TEST_DATA) + "/models/v1_tiny.mofa";

// Run by hand (--gtest_also_run_disabled_tests) only to recreate the file;
// the bytes are frozen once committed.
TEST(ModelFileFixture, DISABLED_WriteV1Fixture) {
  ASSERT_EQ(kModelFileVersion, 1u) << "the v1 fixture is frozen; add a v" << kModelFileVersion
                                   << " one instead";
  std::string error;
  ASSERT_TRUE(write_model_file(kFixture, tiny_model(), false, &error)) << error;
}

TEST(ModelFileFixture, Version1FileStillLoads) {
  ModelFile m;
  std::string error;
  ASSERT_TRUE(read_model_file(kFixture, &m, &error)) << error;
  EXPECT_EQ(m.config["name"], "tiny");
  EXPECT_EQ(m.config["d_model"], 4);
  EXPECT_EQ(m.norm_mean, (std::vector<float>{0.5f, -1.0f, 2.0f}));
  EXPECT_EQ(m.norm_std, (std::vector<float>{1.0f, 0.25f, 3.0f}));
  ASSERT_EQ(m.tensors.size(), 4u);
  const NamedTensor* w = m.find("encoder.weight");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(w->dtype, StorageDtype::kF32);
  EXPECT_EQ(w->data, (std::vector<float>{1.0f, -2.0f, 3.5f, 0.0f, 0.25f, -0.125f}));
  const NamedTensor* b = m.find("encoder.bias");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->dtype, StorageDtype::kF16);
  EXPECT_EQ(b->data, (std::vector<float>{0.0999755859375f, -65504.0f}));  // 0.1 rounded to f16
  ASSERT_NE(m.find("empty"), nullptr);
  EXPECT_EQ(m.find("empty")->shape, (std::vector<int64_t>{0, 4}));
  EXPECT_TRUE(m.find("empty")->data.empty());
  ASSERT_NE(m.find("step"), nullptr);
  EXPECT_TRUE(m.find("step")->shape.empty());
  EXPECT_EQ(m.find("step")->data, std::vector<float>{42.0f});
}

// While version 1 is current the writer must reproduce the fixture byte for
// byte: the layout has not drifted and writing is deterministic.
TEST(ModelFileFixture, WriterReproducesVersion1Bytes) {
  if (kModelFileVersion != 1) GTEST_SKIP() << "the writer has moved on to version " << kModelFileVersion;
  const std::string out =
      (fs::temp_directory_path() / ("mofa_v1_" + std::to_string(::getpid()) + ".mofa")).string();
  std::string error;
  ASSERT_TRUE(write_model_file(out, tiny_model(), false, &error)) << error;
  EXPECT_EQ(slurp(out), slurp(kFixture));
  fs::remove(out);
}

}  // namespace
}  // namespace mofa

// The `mofa eval` protocol with the interpolation baseline: what it must give
// by construction, determinism, and the unpaired variant.
#include <gtest/gtest.h>

#include "clip_fixtures.h"
#include "eval/evaluate.h"
#include "eval/interp.h"
#include "eval/report.h"

using namespace mofa;

namespace {

std::vector<Clip> windows() {
  std::vector<Clip> out;
  for (unsigned i = 0; i < 4; ++i) {
    Clip c = test::random_clip(test::world_aligned_skeleton(), 30 + 5 * i, 20 + i, 0.3f);
    c.fps = 20.0f;
    out.push_back(c);
  }
  return out;
}

EvalMethod interp() {
  return [](const GenerateRequest& req, std::vector<Clip>* out, std::string*) {
    out->assign(1, interpolate_request(test::world_aligned_skeleton(), req));
    return true;
  };
}

TEST(EvalProtocol, InterpIsExactOnKeysAndPath) {
  EvalOptions o;
  o.ks = {1, 5};
  EvalResult r;
  std::string error;
  ASSERT_TRUE(evaluate(windows(), {}, interp(), nullptr, o, nullptr, &r, &error)) << error;
  ASSERT_EQ(r.k.size(), 2u);
  for (const auto& [k, m] : r.k) {
    for (const std::string& name : eval_metric_names()) {
      const bool seam = name == "js_seam" || name == "js_rest" || name == "fs_seam" || name == "fs_rest";
      EXPECT_EQ(m.count(name), seam ? 0u : 1u) << name;  // seam metrics only where seams are given
    }
    EXPECT_NEAR(m.at("kmpjpe").mean, 0.0, 1e-3);
    EXPECT_NEAR(m.at("traj_err").mean, 0.0, 1e-3);
    EXPECT_EQ(m.at("diversity").mean, 0.0);  // one sample
    EXPECT_EQ(m.at("fid").mean, -1.0);       // no encoder
    EXPECT_GT(m.at("mpjpe").mean, 1.0);      // random poses between keys
  }
  // More keys, closer to the truth.
  EXPECT_LT(r.k[5]["mpjpe"].mean, r.k[1]["mpjpe"].mean);
  const nlohmann::json j = eval_result_json(r);
  EXPECT_TRUE(j["k"]["5"]["mpjpe"].contains("mean"));
  EXPECT_TRUE(j["k"]["5"]["mpjpe"].contains("std"));
  EXPECT_NE(eval_markdown({r}).find("| 5 |"), std::string::npos);
}

// With seams, JS and FS are split between the frames near them and the
// rest; a jolt placed at the seam shows in the first only.
TEST(EvalProtocol, SeamMetricsSplitTheClipAtTheSeams) {
  EvalOptions o;
  o.ks = {2};
  o.repeats = 1;
  o.seams = {15};
  auto jolting = [](const GenerateRequest& req, std::vector<Clip>* out, std::string*) {
    Clip c = interpolate_request(test::world_aligned_skeleton(), req);
    for (int f = 15; f < c.num_frames; ++f) c.root_positions[f].x += 2000.0f;  // a 20 m jump at the seam
    out->assign(1, c);
    return true;
  };
  EvalResult plain, jolt;
  std::string error;
  ASSERT_TRUE(evaluate(windows(), {}, interp(), nullptr, o, nullptr, &plain, &error)) << error;
  ASSERT_TRUE(evaluate(windows(), {}, jolting, nullptr, o, nullptr, &jolt, &error)) << error;
  const auto& p = plain.k[2];
  const auto& j = jolt.k[2];
  for (const char* name : {"js_seam", "js_rest", "fs_seam", "fs_rest"}) ASSERT_TRUE(j.count(name)) << name;
  // (random poses between keys make the plain clip jerky everywhere: ~2000 m/s^2)
  EXPECT_GT(j.at("js_seam").mean, 1.3 * p.at("js_seam").mean);
  EXPECT_NEAR(j.at("js_rest").mean, p.at("js_rest").mean, 1e-6 * p.at("js_rest").mean);
  EXPECT_NE(eval_markdown({jolt}).find("JS at seams"), std::string::npos);
  o.seams.clear();
  EvalResult none;
  ASSERT_TRUE(evaluate(windows(), {}, interp(), nullptr, o, nullptr, &none, &error)) << error;
  EXPECT_EQ(eval_markdown({none}).find("JS at seams"), std::string::npos);
}

TEST(EvalProtocol, SameSeedSameNumbersOtherSeedOtherKeys) {
  EvalOptions o;
  o.ks = {3};
  EvalResult a, b, c;
  std::string error;
  ASSERT_TRUE(evaluate(windows(), {}, interp(), nullptr, o, nullptr, &a, &error)) << error;
  ASSERT_TRUE(evaluate(windows(), {}, interp(), nullptr, o, nullptr, &b, &error)) << error;
  o.seed = 9;
  ASSERT_TRUE(evaluate(windows(), {}, interp(), nullptr, o, nullptr, &c, &error)) << error;
  EXPECT_EQ(a.k[3]["mpjpe"].mean, b.k[3]["mpjpe"].mean);
  EXPECT_NE(a.k[3]["mpjpe"].mean, c.k[3]["mpjpe"].mean);
  EXPECT_GT(a.k[3]["mpjpe"].std, 0.0) << "two repeats draw different keys";
  EXPECT_EQ(draw_key_frames(30, 5, 1), draw_key_frames(30, 5, 1));
  const std::vector<int> keys = draw_key_frames(30, 30, 2);
  for (int i = 0; i < 30; ++i) EXPECT_EQ(keys[i], i);
}

TEST(EvalProtocol, UnpairedHasNoMpjpeAndAlignsKeys) {
  EvalOptions o;
  o.ks = {3};
  o.unpaired = true;
  EvalResult r;
  std::string error;
  ASSERT_TRUE(evaluate(windows(), {}, interp(), nullptr, o, nullptr, &r, &error)) << error;
  EXPECT_FALSE(r.k[3].count("mpjpe"));
  // The baseline keeps the other clip's poses exactly (up to where they stand).
  EXPECT_NEAR(r.k[3]["kmpjpe"].mean, 0.0, 1e-2);
  EXPECT_NEAR(r.k[3]["traj_err"].mean, 0.0, 1e-3);
}

TEST(EvalProtocol, MethodErrorsAndBadWindowsAreReported) {
  EvalResult r;
  std::string error;
  EvalMethod broken = [](const GenerateRequest&, std::vector<Clip>*, std::string* e) {
    return *e = "worker failed", false;
  };
  EXPECT_FALSE(evaluate(windows(), {}, broken, nullptr, EvalOptions{}, nullptr, &r, &error));
  EXPECT_EQ(error, "worker failed");
  EXPECT_FALSE(evaluate({}, {}, interp(), nullptr, EvalOptions{}, nullptr, &r, &error));
  EvalOptions unpaired;
  unpaired.unpaired = true;
  EXPECT_FALSE(evaluate({windows()[0]}, {}, interp(), nullptr, unpaired, nullptr, &r, &error));
}

}  // namespace

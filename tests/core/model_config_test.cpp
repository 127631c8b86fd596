// ModelConfig: presets, variant names, the JSON round trip and every way a
// JSON config is refused (the error must name the field).
#include "model/model_config.h"

#include <gtest/gtest.h>

#include <string>

namespace mofa {
namespace {

void expect_equal(const ModelConfig& a, const ModelConfig& b) {
  EXPECT_EQ(a.preset, b.preset);
  EXPECT_EQ(a.variant, b.variant);
  EXPECT_EQ(a.joints, b.joints);
  EXPECT_EQ(a.max_frames, b.max_frames);
  EXPECT_EQ(a.d_model, b.d_model);
  EXPECT_EQ(a.heads, b.heads);
  EXPECT_EQ(a.lmrs_blocks, b.lmrs_blocks);
  EXPECT_EQ(a.cim_layers, b.cim_layers);
  EXPECT_EQ(a.tami_layers, b.tami_layers);
  EXPECT_EQ(a.ffn_mult, b.ffn_mult);
  EXPECT_EQ(a.dropout, b.dropout);
  EXPECT_EQ(a.contact_joints, b.contact_joints);
}

TEST(ModelConfig, Presets) {
  ModelConfig paper, cpu;
  ASSERT_TRUE(model_preset("paper", &paper));
  EXPECT_EQ(paper.preset, "paper");
  EXPECT_EQ(paper.d_model, 512);  // appendix A.2
  EXPECT_EQ(paper.lmrs_blocks, 8);
  EXPECT_EQ(paper.heads, 8);
  EXPECT_EQ(paper.variant, Variant::kMofa);
  EXPECT_EQ(paper.motion_channels(), 21 * 6 + 6);

  ASSERT_TRUE(model_preset("cpu", &cpu));
  EXPECT_EQ(cpu.preset, "cpu");
  EXPECT_LT(cpu.d_model, paper.d_model);
  EXPECT_EQ(cpu.d_model % cpu.heads, 0);
  EXPECT_EQ(cpu.max_frames, 120);
  // The header's defaults are the cpu preset.
  expect_equal(ModelConfig{}, cpu);

  ModelConfig untouched = cpu;
  EXPECT_FALSE(model_preset("gpu", &untouched));
  expect_equal(untouched, cpu);
}

TEST(ModelConfig, VariantNames) {
  const Variant all[] = {Variant::kMofa,  Variant::kBase,   Variant::kFusion,
                         Variant::kNoCim, Variant::kNoLmrs, Variant::kNoTami};
  const char* names[] = {"mofa", "base", "fusion", "no-cim", "no-lmrs", "no-tami"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_STREQ(variant_name(all[i]), names[i]);
    Variant v = Variant::kMofa;
    ASSERT_TRUE(parse_variant(names[i], &v)) << names[i];
    EXPECT_EQ(v, all[i]);
  }
  Variant v = Variant::kBase;
  EXPECT_FALSE(parse_variant("MoFA", &v));
  EXPECT_FALSE(parse_variant("", &v));
  EXPECT_EQ(v, Variant::kBase);
}

TEST(ModelConfig, JsonRoundTripEveryPresetAndVariant) {
  for (const char* preset : {"cpu", "paper"}) {
    for (const char* name : {"mofa", "base", "fusion", "no-cim", "no-lmrs", "no-tami"}) {
      ModelConfig c;
      ASSERT_TRUE(model_preset(preset, &c));
      ASSERT_TRUE(parse_variant(name, &c.variant));
      c.dropout = 0.25f;
      c.joints = 22;
      c.contact_joints = 4;
      const nlohmann::json j = model_config_to_json(c);
      EXPECT_EQ(j.at("variant"), name);
      ModelConfig back;
      std::string error;
      // Through text too: what a model file stores.
      ASSERT_TRUE(model_config_from_json(nlohmann::json::parse(j.dump()), &back, &error)) << error;
      expect_equal(back, c);
    }
  }
}

TEST(ModelConfig, MissingFieldsComeFromTheNamedPreset) {
  ModelConfig c, paper;
  ASSERT_TRUE(model_preset("paper", &paper));
  std::string error;
  ASSERT_TRUE(model_config_from_json({{"preset", "paper"}, {"variant", "no-tami"}}, &c, &error)) << error;
  paper.variant = Variant::kNoTami;
  expect_equal(c, paper);

  ModelConfig cpu;
  ASSERT_TRUE(model_preset("cpu", &cpu));
  ASSERT_TRUE(model_config_from_json(nlohmann::json::object(), &c, &error)) << error;
  expect_equal(c, cpu);

  // A custom preset name must spell out every field.
  nlohmann::json custom = model_config_to_json(cpu);
  custom["preset"] = "custom";
  ASSERT_TRUE(model_config_from_json(custom, &c, &error)) << error;
  EXPECT_EQ(c.preset, "custom");
  // Files from before the contact head have no contact_joints: none.
  custom.erase("contact_joints");
  ASSERT_TRUE(model_config_from_json(custom, &c, &error)) << error;
  EXPECT_EQ(c.contact_joints, 0);
  custom.erase("ffn_mult");
  EXPECT_FALSE(model_config_from_json(custom, &c, &error));
  EXPECT_NE(error.find("ffn_mult"), std::string::npos) << error;
}

TEST(ModelConfig, BadFieldsAreRejectedByName) {
  ModelConfig cpu;
  ASSERT_TRUE(model_preset("cpu", &cpu));
  const nlohmann::json good = model_config_to_json(cpu);
  struct Case {
    const char* field;
    nlohmann::json value;
  };
  const Case cases[] = {
      {"preset", 3},
      {"variant", "mofa2"},
      {"variant", 0},
      {"joints", 0},
      {"joints", "21"},
      {"joints", 21.5},
      {"joints", true},
      {"max_frames", -120},
      {"max_frames", 18446744073709551615ull},
      {"d_model", 129},  // odd
      {"d_model", 0},
      {"heads", 0},
      {"heads", 5},        // does not divide 96
      {"lmrs_blocks", 0},  // that is the no-lmrs variant
      {"lmrs_blocks", nullptr},
      {"cim_layers", 0},
      {"tami_layers", 100000},
      {"ffn_mult", 0},
      {"dropout", 1.0},
      {"dropout", -0.1},
      {"dropout", "0.1"},
      {"contact_joints", -1},
      {"contact_joints", 65},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    j[c.field] = c.value;
    ModelConfig out = cpu;
    out.d_model = 7;  // sentinel: a refused config leaves *out alone
    std::string error;
    EXPECT_FALSE(model_config_from_json(j, &out, &error)) << c.field << " = " << c.value.dump();
    EXPECT_NE(error.find(c.field), std::string::npos) << c.field << ": " << error;
    EXPECT_EQ(out.d_model, 7);
  }

  nlohmann::json typo = good;
  typo["lmrs_block"] = 3;
  ModelConfig out;
  std::string error;
  EXPECT_FALSE(model_config_from_json(typo, &out, &error));
  EXPECT_NE(error.find("lmrs_block"), std::string::npos) << error;

  EXPECT_FALSE(model_config_from_json(nlohmann::json::array({1, 2}), &out, &error));
  EXPECT_FALSE(error.empty());
}

// --size: the sizing study's models differ from the preset only in the
// fields given, and a bad item is refused naming it, leaving the config.
TEST(ModelConfigTest, SizeOverridesOnlyTheFieldsGiven) {
  ModelConfig cpu;
  ASSERT_TRUE(model_preset("cpu", &cpu));
  ModelConfig c = cpu;
  std::string error;
  ASSERT_TRUE(apply_model_size("d_model=192,heads=4,lmrs_blocks=6", &c, &error)) << error;
  EXPECT_EQ(c.d_model, 192);
  EXPECT_EQ(c.heads, 4);
  EXPECT_EQ(c.lmrs_blocks, 6);
  EXPECT_EQ(c.cim_layers, cpu.cim_layers);
  EXPECT_EQ(c.ffn_mult, cpu.ffn_mult);
  EXPECT_EQ(c.preset, "custom");
  // What a model file stores reads back as this size.
  ModelConfig back;
  ASSERT_TRUE(model_config_from_json(model_config_to_json(c), &back, &error)) << error;
  EXPECT_EQ(back.d_model, 192);
  EXPECT_EQ(back.lmrs_blocks, 6);

  for (const char* bad : {"d_model=97", "heads=5", "lmrs_blocks=0", "d_model", "d_model=1x", "dropout=0.2",
                          "lmrs_block=3", ""}) {
    ModelConfig out = cpu;
    EXPECT_FALSE(apply_model_size(bad, &out, &error)) << bad;
    EXPECT_NE(error.find("model size"), std::string::npos) << bad << ": " << error;
    EXPECT_EQ(out.d_model, cpu.d_model) << bad;
    EXPECT_EQ(out.preset, "cpu") << bad;
  }
}

}  // namespace
}  // namespace mofa

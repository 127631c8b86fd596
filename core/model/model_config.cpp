// Presets, variant names and the JSON form of ModelConfig.
//
// JSON: every field of ModelConfig under its own name, the variant by its
// name ("mofa", "base", ...). Reading starts from the preset the "preset"
// field names (default "cpu"), so {"preset": "paper", "variant": "no-tami"}
// is a whole config; a preset name that is not a known preset ("custom")
// requires every field. Unknown fields are errors, not ignored, so a typo
// ("lmrs_block") cannot silently train the default model.
#include "model/model_config.h"

#include "io/assignments.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <limits>

namespace mofa {
namespace {

struct VariantName {
  Variant variant;
  const char* name;
};
constexpr VariantName kVariantNames[] = {
    {Variant::kMofa, "mofa"},    {Variant::kBase, "base"},      {Variant::kFusion, "fusion"},
    {Variant::kNoCim, "no-cim"}, {Variant::kNoLmrs, "no-lmrs"}, {Variant::kNoTami, "no-tami"},
};

const char* const kFields[] = {"preset",      "variant",  "joints",      "max_frames",
                               "d_model",     "heads",    "lmrs_blocks", "cim_layers",
                               "tami_layers", "ffn_mult", "dropout",     "contact_joints", "key_joints"};

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

// Reads integer field `key` into *out if present (or fails if required and
// absent); range [lo, hi] inclusive.
bool read_int(const nlohmann::json& j, const char* key, int lo, int hi, bool required, int* out,
              std::string* error) {
  const auto it = j.find(key);
  if (it == j.end()) return required ? fail(error, std::string(key) + ": missing") : true;
  if (!it->is_number_integer()) return fail(error, std::string(key) + ": expected an integer");
  // Unsigned values above INT64_MAX do not fit get<int64_t>; they are out of
  // range either way.
  const bool too_big = it->is_number_unsigned() && it->get<uint64_t>() > static_cast<uint64_t>(hi);
  const int64_t v = too_big ? int64_t{hi} + 1 : it->get<int64_t>();
  if (v < lo || v > hi) {
    return fail(error, std::string(key) + ": " + it->dump() + " out of range [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
  }
  *out = static_cast<int>(v);
  return true;
}

}  // namespace

bool model_preset(const std::string& name, ModelConfig* out) {
  ModelConfig c;
  if (name == "cpu") {
    // Sized by measurement (ModelBench.DISABLED_Timing, numbers in
    // mofa_model.cpp): a batch-64 x 120-frame training step (forward,
    // backward, AdamW) in 0.6-0.9 s on 2 shared cores, so a few hours see
    // ~10^6 samples; a batch-1 forward in ~3 ms. d = 128 costs ~1.5x that.
    // Two heads, not four: the CPU bmm loops over batch x heads matrices one
    // at a time, and at dh = 24 that loop, not the arithmetic, is the cost
    // (+35% per step measured). FFN x2: the FFN is most of the FLOPs.
    c = ModelConfig{};  // the header's defaults are this preset
  } else if (name == "paper") {
    // Appendix A.2: d = 512, L = 8 blocks, 8 heads. The paper gives no CIM or
    // TAMI depth ("a sequence of self-attention and cross-attention layers");
    // two of each is our reading.
    c.d_model = 512;
    c.heads = 8;
    c.lmrs_blocks = 8;
    c.cim_layers = 2;
    c.tami_layers = 2;
    c.ffn_mult = 4;
    c.dropout = 0.1f;
  } else {
    return false;
  }
  c.preset = name;
  *out = c;
  return true;
}

bool parse_variant(const std::string& name, Variant* out) {
  for (const VariantName& v : kVariantNames) {
    if (name == v.name) {
      *out = v.variant;
      return true;
    }
  }
  return false;
}

const char* variant_name(Variant v) {
  for (const VariantName& n : kVariantNames) {
    if (n.variant == v) return n.name;
  }
  return "unknown";
}

nlohmann::json model_config_to_json(const ModelConfig& c) {
  return nlohmann::json{
      {"preset", c.preset},           {"variant", variant_name(c.variant)},
      {"joints", c.joints},           {"max_frames", c.max_frames},
      {"d_model", c.d_model},         {"heads", c.heads},
      {"lmrs_blocks", c.lmrs_blocks}, {"cim_layers", c.cim_layers},
      {"tami_layers", c.tami_layers}, {"ffn_mult", c.ffn_mult},
      {"dropout", c.dropout},         {"contact_joints", c.contact_joints},
      {"key_joints", c.key_joints},
  };
}

bool model_config_from_json(const nlohmann::json& j, ModelConfig* out, std::string* error) {
  if (!j.is_object()) return fail(error, "model config: expected a JSON object");
  for (const auto& item : j.items()) {
    bool known = false;
    for (const char* f : kFields) known = known || item.key() == f;
    if (!known) return fail(error, item.key() + ": unknown field");
  }

  ModelConfig c;
  std::string preset = "cpu";
  if (const auto it = j.find("preset"); it != j.end()) {
    if (!it->is_string()) return fail(error, "preset: expected a string");
    preset = it->get<std::string>();
  }
  // A known preset supplies every missing field; any other name is a custom
  // config that must spell everything out.
  const bool required = !model_preset(preset, &c);
  c.preset = preset;

  if (const auto it = j.find("variant"); it != j.end()) {
    if (!it->is_string()) return fail(error, "variant: expected a string");
    if (!parse_variant(it->get<std::string>(), &c.variant)) {
      return fail(error,
                  "variant: unknown name " + it->dump() + " (mofa, base, fusion, no-cim, no-lmrs, no-tami)");
    }
  } else if (required) {
    return fail(error, "variant: missing");
  }

  if (!read_int(j, "joints", 1, 512, required, &c.joints, error)) return false;
  if (!read_int(j, "max_frames", 1, 4096, required, &c.max_frames, error)) return false;
  if (!read_int(j, "d_model", 2, 8192, required, &c.d_model, error)) return false;
  if (!read_int(j, "heads", 1, 256, required, &c.heads, error)) return false;
  // Zero blocks or layers are the no-lmrs / no-cim / no-tami variants, not a
  // size, so each variant has exactly one spelling.
  if (!read_int(j, "lmrs_blocks", 1, 256, required, &c.lmrs_blocks, error)) return false;
  if (!read_int(j, "cim_layers", 1, 64, required, &c.cim_layers, error)) return false;
  if (!read_int(j, "tami_layers", 1, 64, required, &c.tami_layers, error)) return false;
  if (!read_int(j, "ffn_mult", 1, 64, required, &c.ffn_mult, error)) return false;
  // Optional even in a custom config: files written before the contact head
  // have none.
  if (!read_int(j, "contact_joints", 0, 64, false, &c.contact_joints, error)) return false;

  // Optional: files written before partial keys take whole poses only.
  if (const auto it = j.find("key_joints"); it != j.end()) {
    if (!it->is_boolean()) return fail(error, "key_joints: expected true or false");
    c.key_joints = it->get<bool>();
  }

  if (const auto it = j.find("dropout"); it != j.end()) {
    if (!it->is_number()) return fail(error, "dropout: expected a number");
    const double p = it->get<double>();
    if (!std::isfinite(p) || p < 0.0 || p >= 1.0) {
      return fail(error, "dropout: " + it->dump() + " out of range [0, 1)");
    }
    c.dropout = static_cast<float>(p);
  } else if (required) {
    return fail(error, "dropout: missing");
  }

  // Sinusoidal encodings pair channels (cos, sin), and heads split d evenly.
  if (c.d_model % 2 != 0) return fail(error, "d_model: " + std::to_string(c.d_model) + " must be even");
  if (c.d_model % c.heads != 0) {
    return fail(
        error, "heads: " + std::to_string(c.heads) + " does not divide d_model " + std::to_string(c.d_model));
  }
  *out = c;
  return true;
}

bool apply_model_size(const std::string& text, ModelConfig* config, std::string* error) {
  static const char* const kSizeFields[] = {"d_model",    "heads",       "lmrs_blocks",
                                            "cim_layers", "tami_layers", "ffn_mult"};
  nlohmann::json j = model_config_to_json(*config);
  std::vector<std::pair<std::string, std::string>> items;
  if (!split_assignments(text, "model size", &items, error)) return false;
  for (const auto& [name, value] : items) {
    bool known = false;
    for (const char* f : kSizeFields) known = known || name == f;
    if (!known) {
      return fail(error, "model size: unknown field '" + name +
                             "' (d_model heads lmrs_blocks cim_layers tami_layers ffn_mult)");
    }
    char* end = nullptr;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (*end != '\0') return fail(error, "model size: bad value in '" + name + "=" + value + "'");
    j[name] = v;
  }
  j["preset"] = "custom";
  std::string why;
  if (!model_config_from_json(j, config, &why)) return fail(error, "model size: " + why);
  return true;
}

}  // namespace mofa

// MoFA model configuration: presets, ablation variants, JSON round trip.
// No LibTorch here: the CLI, the model file and the editor read configs too.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mofa {

// Which architecture the same code builds (the evaluation's ablations):
//  kMofa    the paper's model: CIM -> LMRS -> LMG (m1); TAMI -> GMG (m2)
//  kBase    single stage: fused conditions through LMRS decoded straight to m2
//  kFusion  keyframe features injected again after LMRS (breaks m2 ⟂ k | t, m1)
//  kNoCim   keyframe and trajectory features fused by addition
//  kNoLmrs  no refinement blocks
//  kNoTami  trajectory fused into the local features by addition
enum class Variant { kMofa, kBase, kFusion, kNoCim, kNoLmrs, kNoTami };

struct ModelConfig {
  std::string preset = "cpu";
  Variant variant = Variant::kMofa;
  int joints = 21;       // J; motion channels = 6J + 6 (representation.h)
  int max_frames = 120;  // longest window, 20 fps
  // Defaults are the "cpu" preset (model_config.cpp says why these sizes).
  int d_model = 96;  // hidden size d
  int heads = 2;
  int lmrs_blocks = 4;  // L
  int cim_layers = 1;   // each: self-attention + cross-attention + FFN
  int tami_layers = 1;  // each: cross-attention + FFN
  int ffn_mult = 2;     // FFN hidden size = ffn_mult * d
  float dropout = 0.1f;
  // Foot-contact channels the model predicts beside m2: one per foot joint
  // (clip/contacts.h find_foot_joints, left then right); 0 = no contact head
  // (models from before it, and rigs without feet).
  int contact_joints = 0;
  // Keys may constrain a subset of joints (partial keys): the keyframe
  // encoder reads a mask per joint instead of one per frame. False: models
  // from before partial keys, which take whole poses only.
  bool key_joints = false;

  int local_channels() const { return joints * 6; }
  int motion_channels() const { return joints * 6 + 6; }
};

// "paper": d = 512, 8 LMRS blocks, 8 heads. "cpu": sized to train in a few
// hours on 2 cores. False for an unknown name.
bool model_preset(const std::string& name, ModelConfig* out);
bool parse_variant(const std::string& name, Variant* out);
const char* variant_name(Variant v);

// Sets size fields over *config from "d_model=192,heads=4,lmrs_blocks=6"
// (d_model heads lmrs_blocks cim_layers tami_layers ffn_mult), checked as the
// JSON reader checks them; the preset becomes "custom" since the size is no
// longer the preset's. False with *error naming the item.
bool apply_model_size(const std::string& text, ModelConfig* config, std::string* error);

nlohmann::json model_config_to_json(const ModelConfig& config);
// Checks every field (types, ranges, d_model % heads); error names the field.
bool model_config_from_json(const nlohmann::json& j, ModelConfig* out, std::string* error);

}  // namespace mofa
